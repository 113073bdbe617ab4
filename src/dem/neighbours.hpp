// Neighbour search: a uniform cell grid builds a Verlet half list with a skin; it is
// rebuilt only when some sphere has moved more than half the skin since the last build.
// Contact history survives rebuilds (old and new lists are merged pair by pair).
#pragma once
#include "dem/model.hpp"
#include "dem/state.hpp"

namespace dem {

// True when a sphere has moved more than skin/2 since the last build (or none was built).
bool needs_rebuild(const Model& model, const State& state);
void rebuild_neighbours(const Model& model, State& state);

}  // namespace dem
