// The mutable state of a run (cf. MuJoCo's mjData): bodies and their spheres as
// structure-of-arrays, contact history, counters. Sized once; the step allocates nothing
// once its buffers have reached their working size.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "dem/contact_batch.hpp"
#include "dem/row_blocks.hpp"
#include "dem/model.hpp"

namespace dem {

// Below this many spheres (or bodies) a loop runs on one thread: forking costs more than it saves.
constexpr std::size_t kParallelMin = 512;
// Mesh contacts a sphere can keep history for at once (more are evaluated without history).
constexpr int kMeshSlots = 6;

// Pairwise contact memory, keyed by the sphere pair (i < j) or (sphere, wall).
struct ContactHistory {
  Vec3 tangential = Vec3::Zero();  // accumulated tangential displacement δ_t
  Vec3 rolling = Vec3::Zero();     // epsd rolling-spring torque
};

// The same memory for many contacts, in two columns: a run whose laws keep no rolling spring
// (cdt, none) leaves `rolling` empty and never loads it, which halves the history the pair
// loop streams through (contact k: tangential[k], rolling[k]).
struct HistoryColumns {
  std::vector<Vec3> tangential;  // accumulated tangential displacement δ_t
  std::vector<Vec3> rolling;     // epsd rolling-spring torque; empty unless a law has one
  // n contacts, the new ones empty (existing ones kept by resize, cleared by assign)
  void resize(std::size_t n, bool with_rolling) {
    tangential.resize(n, Vec3::Zero());
    rolling.resize(with_rolling ? n : 0, Vec3::Zero());
  }
  void assign(std::size_t n, bool with_rolling) {
    tangential.assign(n, Vec3::Zero());
    rolling.assign(with_rolling ? n : 0, Vec3::Zero());
  }
  void clear(std::size_t k) {
    tangential[k].setZero();
    if (!rolling.empty()) rolling[k].setZero();
  }
  void swap(HistoryColumns& o) {
    tangential.swap(o.tangential);
    rolling.swap(o.rolling);
  }
};

struct NeighbourList {
  // half list in CSR form: for sphere i, partners j > i at pair[start[i] .. start[i+1]),
  // those touching at the build first, each group in ascending j (neighbours.cpp)
  std::vector<std::int32_t> start;     // (n_spheres + 1)
  std::vector<std::int32_t> partner;   // (n_pairs)
  HistoryColumns history;              // (n_pairs)
  std::vector<char> touching;          // (n_pairs) in contact at the last force evaluation
  // (n_spheres) where each row's pairs touching at the build end: what the pair loop fetches
  // ahead (a hint only; rebuilt from touching when missing, as after a checkpoint's read)
  std::vector<std::int32_t> touching_end;
  // per-pair results for the partner j, gathered per sphere in a fixed order (deterministic
  // for any thread count); sphere i's share is summed in the pair loop itself
  std::vector<Vec3> force;             // (n_pairs) on i (j gets -force)
  std::vector<Vec3> torque_j;          // (n_pairs) on j, about its centre
  // reverse lists: for sphere j, the pairs p in which it is the partner
  std::vector<std::int32_t> gather_start, gather;
  // (a sphere in a share's interior, see neighbours.hpp, has its partner-side forces taken
  // off its own sums by the pair loop, in its backward pair order, with no slots)
  std::vector<char> boundary;                       // (n_spheres) 1: gathered from the slots
  // wall contacts: per sphere, one history slot per wall (few walls), kept every step
  HistoryColumns wall_history;               // (n_spheres x n_walls)
  std::vector<std::uint64_t> wall_mask;      // (n_spheres) walls within reach at the last build (bit w)
  std::vector<Vec3> position_at_build;       // (n_spheres)
  // with per-sphere skins (Model::per_sphere_skin): how far each sphere may move from its
  // position at the build before the list is rebuilt, half its skin (n_spheres; else empty)
  std::vector<double> half_skin;
  // mesh walls: candidate triangles per sphere (CSR, rebuilt with the list) and a few
  // history slots per sphere keyed by facet id (-1 = free)
  std::vector<std::int32_t> mesh_start, mesh_candidate;
  std::vector<std::int32_t> mesh_slot_key;         // (n_spheres x kMeshSlots)
  std::vector<ContactHistory> mesh_slot_history;   // (n_spheres x kMeshSlots)
  // triangle bins on the sphere grid (built when the grid changes)
  std::vector<std::int32_t> tri_cell_start, tri_cell_item;
  double tri_grid_cell = 0;
  std::int64_t builds = 0;
  // cell-grid work arrays and the next list under construction: kept between builds so a
  // rebuild reuses their capacity instead of allocating
  std::vector<std::int32_t> cell_sphere, sphere_cell, fill;
  // the grid's cells that hold spheres: cell_range[c] holds cell c's run of cell_sphere only
  // while its stamp is the current build's, so an empty cell is never written or read back
  // and a build costs what the spheres do, not what the domain's volume does (a heap's domain
  // is mostly empty: a stream above a bed)
  struct CellRange {
    std::uint32_t stamp = 0;
    std::int32_t first = 0, count = 0;
  };
  std::vector<CellRange> cell_range;
  std::uint32_t cell_stamp = 0;
  std::vector<std::int32_t> occupied_cells;
  RowBlocks row_blocks;  // the list's rows as found, per block of spheres (row_blocks.hpp)
  // bodies not all single spheres: each live body's partner bodies b > a whose bounding
  // spheres come within the skin (CSR in body order), found on a grid of their own
  std::vector<std::int32_t> body_start, body_partner;
  std::vector<double> body_reach;  // (n_bodies) bounding radius
  std::vector<CellRange> body_cell_range;
  std::uint32_t body_cell_stamp = 0;
  std::vector<std::int32_t> body_cell, body_cell_body, body_occupied_cells;
  RowBlocks body_blocks;

  std::vector<std::int32_t> old_sphere;  // after a reorder: new sphere index -> old (else empty)
  std::vector<std::int32_t> next_start, next_partner;
  HistoryColumns next_history;
  std::vector<char> next_touching;
  // each thread's share of the step's work (see neighbours.hpp): share_body[t] is the first
  // body of thread t's share, and share_inner_body[t] its first body none of whose spheres
  // is a partner of a sphere in an earlier share (its forces need nothing from another
  // thread); recomputed after each build, when the thread count changes and when the
  // threads' measured times drift apart; share_cross_sphere[t] is the first sphere of share t
  // with a partner in a later share (its pair loop does those first)
  std::vector<std::int32_t> share_body, share_inner_body, share_cross_sphere;
  // per share, the number of the force evaluation whose pairs with later shares it has
  // finished (step.cpp: a later share's boundary waits for it; atomic access)
  std::vector<std::int64_t> share_crossed;
  std::int64_t evaluations = 0;
  std::int64_t shares_at_build = -1;
  // the fraction of the modelled cost each share was given, and the seconds each thread has
  // spent on its share's forces since: the next partition moves work towards the faster ones
  std::vector<double> share_fraction, share_seconds;
  std::vector<double> share_body_cost;              // ensure_shares' scratch: each body's modelled cost
  std::vector<std::int32_t> share_far_partner;      // and each sphere's furthest partner body (-1: none)
  // each thread's batch of touching pairs and wall contacts for the force law (contact_batch.hpp)
  std::vector<ContactBatch> batches;
};

struct FactoryState {
  std::vector<std::int64_t> remaining;  // (n_mix)
  std::int64_t inserted = 0;
  double next_time = 0;                 // next insertion round
  double last_placement = 0;            // time of the last successful placement
  bool finished = false;
  std::uint64_t rng_state[4] = {};      // xoshiro256** state (serialisable)
};

struct State {
  double time = 0;
  std::int64_t steps = 0;
  // bodies (n_bodies)
  std::vector<std::int64_t> body_id;
  std::vector<int> body_shape;
  std::vector<char> alive;
  std::vector<Vec3> position, velocity;
  std::vector<Quat> orientation;       // body frame -> world
  std::vector<Vec3> angular_momentum;  // world frame
  std::vector<Vec3> angular_velocity;  // world frame, derived from the momentum
  std::vector<Vec3> force, torque;     // world frame accumulators
  std::vector<double> body_mass, body_inertia_min;  // copied from the shape for the contact loop
  std::vector<std::int32_t> first_sphere;  // (n_bodies + 1) spheres of body b: [first[b], first[b+1])
  // spheres (n_spheres)
  std::vector<std::int32_t> sphere_body;
  std::vector<std::int32_t> sphere_index;  // index within its shape's template
  std::vector<double> sphere_radius;
  std::vector<int> sphere_material;
  std::vector<Vec3> sphere_position;       // world
  std::vector<Vec3> sphere_force, sphere_torque;
  NeighbourList neighbours;
  std::vector<FactoryState> factories;
  std::int64_t next_body_id = 1;
  std::int64_t bodies_lost = 0;
  double settled_since = -1;           // time the settled criterion started to hold (-1: not)

  std::size_t n_bodies() const { return position.size(); }
  std::size_t n_spheres() const { return sphere_body.size(); }
  std::size_t n_alive() const;
};

// Creates the state of the model's initial bodies.
State initial_state(const Model& model);
// Reserves room for this many bodies and spheres in every per-body and per-sphere array.
void reserve_state(State& state, std::size_t bodies, std::size_t spheres);
// Adds one body (the initial bodies, and factories while running).
void add_body(const Model& model, State& state, const InitialBody& body, std::int64_t id);
// World angular velocity of body b from its angular momentum (inline: the step calls it for
// every body twice).
inline Vec3 angular_velocity_of(const Model& model, const State& s, std::size_t b) {
  const Shape& shape = model.shapes[s.body_shape[b]];
  if (shape.isotropic) return s.angular_momentum[b] * shape.inv_inertia.x();
  const Eigen::Matrix3d r = s.orientation[b].toRotationMatrix();
  const Vec3 body_l = r.transpose() * s.angular_momentum[b];
  return r * body_l.cwiseProduct(shape.inv_inertia);
}
// Bytes held by the state's arrays (capacity, neighbour list and work buffers included).
std::size_t state_bytes(const State& state);

// A state read from a file checked against the model before any step reads it: every array
// its length, every index (a body's shape and spheres, a sphere's body and template slot, a
// list partner, a mesh candidate, a factory's mix) in range. Returns what is wrong, or "".
std::string check_state(const Model& model, const State& state);
// Kinetic energy (translational + rotational) of the live bodies.
double kinetic_energy(const Model& model, const State& state);
// The fastest live body's centre speed (m/s; 0 with none).
double max_body_speed(const State& state);

}  // namespace dem
