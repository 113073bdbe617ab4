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
  // every factory mix entry naming `from` names `to` instead (a shape the scenario defines
  // or includes, or a file under assets/clumps added as a [[shape]])
  struct ShapeSwap {
    std::string from, to;
  };
  std::vector<ShapeSwap> shape_swaps;
};

// The scenario at `file` with its `include`d tables appended to its own (as the loader counts
// them), every shape and mesh file path made absolute, and `edits` applied; the text is
// checked by compiling it. Throws InputError naming the file for a scenario that does not
// load, or an edit that cannot apply (a rolling friction where every pair has rolling_model
// "none", an unknown shape).
std::string self_contained_scenario(const std::filesystem::path& file, const ScenarioEdits& edits = {});

// Every [[interaction]] table of that scenario (its own and its includes'), edited, as a file
// that can be included in place of the one(s) that held them; `header` (comment lines) first.
std::string interactions_include(const std::filesystem::path& file, const ScenarioEdits& edits, const std::string& header);

}  // namespace scenario
