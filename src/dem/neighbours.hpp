// Neighbour search: a uniform cell grid builds a Verlet half list with a skin; it is
// rebuilt only when some sphere has moved more than half the skin since the last build.
// Contact history survives rebuilds (old and new lists are merged pair by pair).
#pragma once
#include "dem/model.hpp"
#include "dem/state.hpp"

namespace dem {

// True when the state's list is for its spheres as they are now: built for every sphere
// (with a half skin each where the model has per-sphere skins); its steps then need only
// check how far each sphere has moved since.
bool list_is_current(const Model& model, const State& state);
// True when a sphere has moved more than its half skin since the last build (or the list is
// not current).
bool needs_rebuild(const Model& model, const State& state);
void rebuild_neighbours(const Model& model, State& state);
// Each row's leading run of touching pairs (NeighbourList::touching_end) from the touching
// flags, for a list read from a checkpoint; a build notes them as it places the rows.
void note_touching_ends(NeighbourList& list);

// The step's work split between threads: each thread owns a contiguous run of whole bodies
// and their spheres (cell order, so a compact block of space), balanced as ensure_shares
// says, and the same thread handles them in every loop of the step. Data then stays in the cache of the
// core that writes it; only the spheres at a share's boundary are read across cores.
// Dynamic scheduling handed the same sphere to a random thread each loop and step, and the
// cache lines moving between the cores cost more than the second core gained.
// Bodies [inner_body, body_end) of a share are its interior: no sphere of an earlier share
// has one of theirs as a list partner, so their forces are complete once this thread's own
// pairs are; only the boundary bodies [body_begin, inner_body) wait for the other threads.
// Spheres [cross_sphere, sphere_end) include every sphere with a partner in a later share:
// the pair loop runs backwards from the end, so those pairs are done first and the later
// shares' boundaries rarely wait.
struct WorkShare {
  int index = 0;
  std::int64_t body_begin = 0, inner_body = 0, body_end = 0;
  std::int64_t sphere_begin = 0, inner_sphere = 0, sphere_end = 0;
  std::int64_t cross_sphere = 0;
};
// Threads for a loop over n spheres: one below kParallelMin, where handing out the work
// costs more than it saves; else OpenMP's count (--threads, OMP_NUM_THREADS).
int threads_for(std::size_t n);
// Recomputes the shares for this many threads if the list was rebuilt or the count changed.
// The modelled cost (pairs listed and touching, walls in reach) is corrected by the time each
// thread measured on its share's forces since the last partition (state.neighbours.share_seconds): a
// cost model alone left one thread 40 % busier on the settled bench bed, and a core shared
// with another process is slower whatever the model says. Where a body goes changes no result.
void ensure_shares(State& state, int threads);
// Share t of `threads`; the last one extends to bodies added since the shares were made.
WorkShare share_of(const State& state, int t, int threads);

}  // namespace dem
