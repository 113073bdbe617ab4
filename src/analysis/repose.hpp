// Angle of repose of a heap's two flanks from its free-surface profile.
#pragma once
#include <optional>
#include <vector>

namespace analysis {

struct FlankFit {
  double angle_deg = 0;   // atan(|slope|) of the fitted line
  double r2 = 0;          // coefficient of determination of the fit
  int points = 0;         // surface samples used
  double from_mm = 0, to_mm = 0;  // x range of the fit
};

struct Repose {
  std::optional<FlankFit> left, right;
  double peak_x_mm = 0, peak_height_mm = 0;
};

// surface_x_mm / surface_h_mm: the free surface sampled left to right (height above the
// floor; NaN where there is no heap). walls_mm: the container's inner walls (x). Each flank
// is fitted by least squares over the middle of its run, away from the peak and the wall:
// from 15 % to 80 % of the way from the wall towards the peak, and only where the surface
// is above 5 % of the peak height (the foot of a flank spreading on the floor is not the
// slope). A flank with fewer than 5 samples there has no angle.
Repose angle_of_repose(const std::vector<double>& surface_x_mm, const std::vector<double>& surface_h_mm,
                       double left_wall_mm, double right_wall_mm);

}  // namespace analysis
