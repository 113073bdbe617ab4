// One time step: dem::step(model, state). Velocity Verlet for translation; for rotation a
// half kick of the angular momentum, a free-rotor drift by symmetric splitting about the
// body axes (Dullweber, Reich & Leimkuhler 1997: it keeps |L| exactly and the energy of a
// free asymmetric body bounded), and a second half kick.
#pragma once
#include <string>

#include "dem/model.hpp"
#include "dem/state.hpp"

namespace dem {

struct StepDiagnostics {
  double max_overlap_ratio = 0;   // largest overlap / smaller radius of the step
  std::int64_t worst_body = -1;   // body id with that overlap
  int contacts = 0;               // touching pairs and wall contacts
};

// Computes the forces of the current positions (call once before the first step).
StepDiagnostics compute_forces(const Model& model, State& state);
// Advances one time step. Throws core::RunError when the run becomes unstable: a NaN, or an
// overlap above 5 % of a sphere's radius, naming the body, the time and the likely cause.
StepDiagnostics step(const Model& model, State& state);

}  // namespace dem
