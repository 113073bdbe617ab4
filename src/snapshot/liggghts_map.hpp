// The type map an exported LIGGGHTS deck carries (`segheap-map.json`): LIGGGHTS knows atom
// types 1..N and multisphere types 1..M, segheap knows materials and shapes by name. Atom
// type k is material k-1, multisphere (template) type k is shape k-1, in the snapshot
// skeleton's order, so an imported dump becomes a snapshot with the scenario's names,
// colours, shapes and container.
#pragma once
#include <filesystem>
#include <string>

#include "snapshot/snapshot.hpp"

namespace snapshot {

struct LiggghtsMap {
  std::string segheap_version, scenario;
  double time_step = 0;      // s, converts dump timesteps into time
  bool multisphere = false;  // bodies are clumps grouped by `mol`; else each atom is a body
  Snapshot skeleton;         // materials, shapes and container; no bodies
};

std::string encode_map(const LiggghtsMap& map);
// Throws core::InputError naming `where` for anything that is not a segheap type map.
LiggghtsMap decode_map(const std::string& text, const std::string& where);
LiggghtsMap read_map(const std::filesystem::path& file);

}  // namespace snapshot
