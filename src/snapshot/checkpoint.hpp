// Checkpoints: the complete state of a run (bodies, spheres, neighbour list and contact
// history, factories and their generators, output bookkeeping) and the scenario text it
// was compiled from (written by `simulate` as one self-contained file, includes appended), so
// `segheap simulate --resume DIR` continues bit for bit.
//
// Format (little-endian): "SEGHEAPC" | u32 version | u32 0x01020304 | str scenario path |
// str scenario text | f64 duration | i32 snapshots written | u32 n, n x (f64 time, str file)
// for the VTK series | the state's scalars and arrays (each array: u64 count + raw bytes) |
// u64 FNV-1a hash of every byte before it. Anything else is refused, never half-read.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dem/state.hpp"

namespace snapshot {

// 5: per-sphere skins (dem::NeighbourList::half_skin); 4: the run's wall time so far; 3: the
// word-lane checksum (core/hash.hpp); 2: contact history in two columns
constexpr std::uint32_t kCheckpointVersion = 5;

struct RunRecord {
  std::string scenario_path, scenario_text;
  double duration = 0;
  int snapshots_written = 0;
  std::vector<std::pair<double, std::string>> vtk_files;
  // wall seconds the run has taken up to this checkpoint, over every stretch it ran in (the
  // work a stretch did after its last checkpoint is redone, and counted once); not known
  // from a checkpoint of format 2 or 3
  std::optional<double> wall_s = 0.0;
};

// Written to a temporary file and renamed over `file`: a crash mid-write leaves the
// previous checkpoint whole.
void write_checkpoint(const std::filesystem::path& file, const RunRecord& record, const dem::State& state);
// Throws core::InputError naming the file when it is missing, foreign, truncated or corrupt.
std::pair<RunRecord, dem::State> read_checkpoint(const std::filesystem::path& file);

// The checksum a checkpoint ends with (its last 8 bytes) as 16 hex digits, read without reading
// the file whole: what names one checkpoint among those a folder held (a run that ended at its
// duration keeps its last one, and its summary.json says which). Nothing when there is no
// checkpoint there, or the file is too short or foreign to be one; not a check of its contents.
std::optional<std::string> checkpoint_checksum(const std::filesystem::path& file);

}  // namespace snapshot
