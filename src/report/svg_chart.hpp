// Charts drawn as inline SVG for the HTML report: axes with ticks and labels, a legend, every
// label escaped. (The PNG charts beside the results are gnuplot's; a page that must stand
// alone and scale when printed gets vectors.)
#pragma once
#include <cmath>
#include <string>
#include <vector>

namespace report {

// Grouped bars: one group per species, one bar per series, with an optional marker (the
// random-mixture CoV ± sd), an optional range whisker (the grid-offset range) and a line.
struct SvgBars {
  std::string title, y_label;
  std::vector<std::string> groups, series;
  std::vector<std::vector<double>> value;              // [series][group]; NaN: no bar
  std::vector<std::vector<double>> marker, marker_sd;  // [series][group]; NaN: none
  std::string marker_label = "random mixture (\xC2\xB1sd)";
  std::vector<std::vector<double>> lo, hi;             // [series][group]; NaN: none
  std::string range_label = "range over grid offsets";
  double reference = NAN;
  std::string reference_label;
};
std::string svg_bars(const SvgBars& c);

// Points against a swept parameter, a fitted curve, a target line and a check point.
struct SvgTrend {
  std::string title, x_label, y_label, points_label = "measured", fit_label = "fit", target_label = "target",
                                       check_label = "check run";
  std::vector<double> x, y, fit_x, fit_y;
  double target = NAN, check_x = NAN, check_y = NAN;
};
std::string svg_trend(const SvgTrend& c);

// Tick positions covering [lo, hi] with a round step (1, 2, 2.5 or 5 times a power of 10).
std::vector<double> nice_ticks(double lo, double hi, int about = 5);

}  // namespace report
