// A scenario written again as one self-contained file, with a few values changed: the runs of
// a calibration or a study are each a normal `segheap simulate` folder whose scenario.toml
// says exactly what ran, compiles the same from any folder, and resumes like any other run.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace scenario {

struct ScenarioEdits {
  // every [[interaction]] that a particle can take part in (at least one of its materials is
  // a shape's material) gets this rolling_friction; pairs of wall materials stay as written
  std::optional<double> rolling_friction;
  std::optional<unsigned long> seed;  // simulation.seed
  // geometric similarity in the plane of the front wall, for a smaller heap: the one [[wall]]
  // box's width and height times this (its left wall and floor stay), the funnel and factory
  // regions moved with the box's centre and lowered so the feed's height above the floor
  // scales too (the drop onto the heap is what spreads it), the domain following, and every
  // factory's count (counts, total_count, total_mass, total_volume) times its square, so the
  // heap fills the box wall to wall as before. Particle sizes, the depth, the funnel's shape
  // and the materials stay. Scenarios with mesh walls are refused (a mesh cannot be told how
  // to follow).
  std::optional<double> width_scale;
  // the one shape the scenario's factories pour is replaced by this one: a shape the scenario
  // defines or includes, else a shipped template (assets/clumps/NAME.toml, lower case); a
  // scenario pouring several shapes is refused
  std::optional<std::string> poured_shape;
};

// The scenario at `file` with its `include`d tables appended to its own (as the loader counts
// them), every shape and mesh file path made absolute, and `edits` applied; the text is
// checked by compiling it. Throws InputError naming the file for a scenario that does not
// load, or an edit that cannot apply (a particle pair with rolling_model "none" given a rolling
// friction, an unknown shape, several shapes poured).
std::string self_contained_scenario(const std::filesystem::path& file, const ScenarioEdits& edits = {});

// Every [[interaction]] table of that scenario (its own and its includes'), edited, as a file
// that can be included in place of the one(s) that held them; `header` (comment lines) first.
std::string interactions_include(const std::filesystem::path& file, const ScenarioEdits& edits, const std::string& header);

}  // namespace scenario
