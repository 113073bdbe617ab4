// `segheap calibrate clumps`: the sensitivity of the angle of repose to the spheres per clump
// (the paper's Fig. 6). The same heap once per clump template (the scenario's factories pour
// each in turn, same count), each heap's angle beside what it cost (spheres, time step, steps,
// wall time), so a user sees what a finer clump buys.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "study/heap_angle.hpp"
#include "study/run_set.hpp"

namespace study {

struct ClumpSweepOptions {
  std::filesystem::path scenario;
  std::vector<std::string> shapes;   // templates, e.g. TAED-1, TAED-3, TAED-5, TAED-10
  std::filesystem::path out;
  RunSetOptions runs;
};

struct ClumpSweep {
  std::vector<std::string> shapes;
  std::vector<HeapAngle> heaps;      // value: spheres per clump
  std::vector<std::filesystem::path> files;
};

// Runs (resuming) and measures every heap, writes clumps.json and clumps.png. InputError for
// an unknown shape or a scenario pouring several shapes; RunError when a heap fails.
ClumpSweep calibrate_clumps(const ClumpSweepOptions& options);

}  // namespace study
