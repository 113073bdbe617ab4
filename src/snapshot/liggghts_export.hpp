// `segheap export liggghts`: a compiled scenario as a LIGGGHTS 3.8 deck, for runs too big for
// one machine (MPI on a cluster). The deck is the same experiment: materials and per-pair
// coefficients, Hertz with tangential history and the rolling model, the walls as STL meshes
// or primitive planes, the shapes as multisphere templates carrying segheap's union mass
// properties, one insertion per factory and shape with segheap's counts and rates, and a
// `dump custom` that `segheap import liggghts` reads back. A setting LIGGGHTS cannot express
// the same way is refused (core::InputError naming the scenario), never dropped.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "dem/model.hpp"

namespace snapshot {

struct ExportedDeck {
  // (file name, content): the deck `in.segheap`, the type map `segheap-map.json` and the
  // walls' STL files, all plain names in one folder.
  std::vector<std::pair<std::string, std::string>> files;
  std::vector<std::string> notes;  // how segheap settings were translated, one line each
};

// The deck's input file and the type map's names.
inline constexpr const char* kDeckFile = "in.segheap";
inline constexpr const char* kMapFile = "segheap-map.json";

// Builds the deck in memory (nothing written): throws core::InputError(scenario, reason) for
// settings LIGGGHTS cannot reproduce.
ExportedDeck export_liggghts(const dem::Model& model, const std::string& scenario_name);

}  // namespace snapshot
