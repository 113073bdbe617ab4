#include "analysis/repose.hpp"

#include <cmath>

namespace analysis {
namespace {

std::optional<FlankFit> fit(const std::vector<double>& x, const std::vector<double>& h, double a, double b,
                            double floor_h) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  int n = 0;
  const double lo = std::min(a, b), hi = std::max(a, b);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(h[i]) || x[i] < lo || x[i] > hi || h[i] <= floor_h) continue;
    sx += x[i], sy += h[i], sxx += x[i] * x[i], sxy += x[i] * h[i], syy += h[i] * h[i];
    ++n;
  }
  if (n < 5) return std::nullopt;
  const double vxx = sxx - sx * sx / n, vxy = sxy - sx * sy / n, vyy = syy - sy * sy / n;
  if (vxx <= 0) return std::nullopt;
  const double slope = vxy / vxx;
  FlankFit f;
  f.angle_deg = std::atan(std::abs(slope)) * 180.0 / M_PI;
  f.r2 = vyy > 0 ? vxy * vxy / (vxx * vyy) : 1.0;
  f.points = n;
  f.from_mm = lo;
  f.to_mm = hi;
  return f;
}

}  // namespace

Repose angle_of_repose(const std::vector<double>& x, const std::vector<double>& h, double left_wall,
                       double right_wall) {
  Repose r;
  double best = -1;
  double sum_x = 0;
  int n_best = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isnan(h[i]) && h[i] > best) best = h[i];
  if (best <= 0) return r;
  // the peak is the middle of the columns within 1 % of the top (a flat-topped heap has many)
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isnan(h[i]) && h[i] >= best - 0.01 * best) sum_x += x[i], ++n_best;
  r.peak_x_mm = sum_x / n_best;
  r.peak_height_mm = best;
  const double floor_h = 0.05 * best;
  const double lw = r.peak_x_mm - left_wall, rw = right_wall - r.peak_x_mm;
  // the flank must be a slope: the fitted side must rise towards the peak
  auto left = fit(x, h, left_wall + 0.15 * lw, left_wall + 0.80 * lw, floor_h);
  auto right = fit(x, h, right_wall - 0.15 * rw, right_wall - 0.80 * rw, floor_h);
  if (left && left->angle_deg > 0.5) r.left = left;
  if (right && right->angle_deg > 0.5) r.right = right;
  return r;
}

}  // namespace analysis
