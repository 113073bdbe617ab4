// `segheap import liggghts`: LIGGGHTS dumps of an exported deck -> a segheap snapshot, so
// render, analyse, layers and repose work on a LIGGGHTS run as on segheap's own.
// Spheres become bodies: grouped by `mol` for multisphere runs (each group matched to its
// template by atom type and radii, its pose fitted by least squares — Kabsch — to the
// template's spheres, its velocity and spin from the spheres' velocities), one body per
// atom otherwise. Species come from atom types through the deck's type map.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "snapshot/liggghts_map.hpp"
#include "snapshot/snapshot.hpp"

namespace snapshot {

struct ImportResult {
  Snapshot snapshot;
  std::int64_t step = 0;
  std::vector<std::int64_t> steps_available;  // every step the dumps hold, ascending
  std::size_t atoms = 0;
  double max_fit_error = 0;  // m, largest distance of a sphere from its fitted template position
};

// Reads the dumps (several files of one step are merged: per-rank dumps; a file with several
// frames offers each) and imports `step`, or the last step when none is given. Throws
// core::InputError naming the file or step for anything that does not fit the map.
ImportResult import_liggghts(const std::vector<std::filesystem::path>& dumps, const LiggghtsMap& map,
                             std::optional<std::int64_t> step = std::nullopt);

// The type map beside a dump: segheap-map.json in the dump's folder or one of the two above it.
std::optional<std::filesystem::path> find_map_for(const std::filesystem::path& dump);

}  // namespace snapshot
