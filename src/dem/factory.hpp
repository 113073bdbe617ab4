// Factories: non-overlapping bodies inserted into a box or cylinder, all at once or at a
// rate. A full region makes a rate factory wait and retry; a factory that cannot place its
// bodies says so (core::RunError) instead of hanging.
#pragma once
#include <cstdint>

#include "dem/model.hpp"
#include "dem/state.hpp"

namespace dem {

// Sets up the factories' state (seeded from the model's seed) and reserves the arrays for
// every body they will insert, so insertion does not reallocate mid-run.
void init_factories(const Model& model, State& state);
// Inserts the bodies due at the state's time; returns how many were inserted.
std::int64_t run_factories(const Model& model, State& state);
bool factories_finished(const State& state);

// A small, fast, serialisable generator (xoshiro256**), seeded by splitmix64.
struct Xoshiro {
  std::uint64_t* s;
  std::uint64_t next();
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
  static void seed(std::uint64_t* state, std::uint64_t seed);
};

}  // namespace dem
