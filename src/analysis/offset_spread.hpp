// The CoV over a set of shifted bin grids, and its spread (mean, range, sd) per species.
// The anchored grid starts at the box's bottom-left corner; shifting it by a fraction of a
// bin changes which particles share a bin, and so the CoV. The grid is shifted by
// (i, j) · bin / steps for i, j in 0 .. steps − 1 (right and up) and the CoV recomputed on
// each, with the same min_coverage rule; offset (0, 0) is the anchored grid itself.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace analysis {

struct GridOffset {
  double dx_mm = 0, dy_mm = 0;  // the shift, right and up (up: z for 3-D bins)
  std::size_t bins_used = 0;    // 0: no bin qualified at this offset (its CoVs are NaN)
  std::vector<double> cov;      // per species
};

struct OffsetSpread {
  std::string name;
  // over the offsets with at least 2 bins and a finite CoV (one bin has CoV 0 by construction); NaN if none
  double mean = 0, min = 0, max = 0, sd = 0;
  std::size_t offsets = 0;                    // how many those are
};

struct GridOffsets {
  int steps = 0;
  double step_mm = 0;
  std::vector<GridOffset> offsets;   // steps² of them, offset (0, 0) first
  std::vector<OffsetSpread> species;
  std::size_t bins_min = 0, bins_max = 0;  // bins used, over the offsets
};

// The spread of each species' CoV over the offsets (offsets in row order, (0, 0) first).
GridOffsets summarise_offsets(std::vector<GridOffset> offsets, const std::vector<std::string>& names, int steps,
                              double bin_mm);

// core::InputError("--grid-offsets") unless 1 <= steps <= 16.
void check_offset_steps(int steps);

}  // namespace analysis
