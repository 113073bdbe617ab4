// Charts and maps through gnuplot (Debian's gnuplot-nox, pngcairo terminal): segheap writes
// the data and a script, gnuplot draws axes, labels, legends and colour bars. Chosen over
// drawing pixels ourselves (no axes, no text worth reading) and over an HTML chart (needs a
// browser to become a picture); see ARCHITECTURE.md.
#pragma once
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace report {

bool gnuplot_available();

// A gnuplot string literal that holds `text` as data only (every character but letters
// and spaces escaped); the scripts below put all text from inputs through it and draw
// with `noenhanced` text, so a name shows as typed and is never run.
std::string gnuplot_string(const std::string& text);

// Runs `script` (which must `set output` to a file inside `dir`) with `dir` as the working
// directory. Throws core::RunError with gnuplot's message when it fails or is missing.
void run_gnuplot(const std::string& script, const std::filesystem::path& dir);

// A map of per-bin values (0..1) on the box's bin grid: unused bins blank, axes in mm.
struct BinMap {
  std::string title, colour_label;
  double bin_mm = 10;
  std::vector<int> col, row;
  std::vector<double> value;
  std::vector<double> surface_x_mm, surface_z_mm;  // optional free-surface line
  double width_mm = 0, height_mm = 0;              // extent of the axes (0: the bins')
};
std::string bin_map_script(const BinMap& m, const std::string& png_name);

// Grouped bars: one group per species, one bar per source, each with its random-mixture
// baseline marked (a black tick with its ±sd).
struct CovChart {
  std::string title;
  std::vector<std::string> species;                   // groups
  std::vector<std::string> sources;                   // bars in each group
  std::vector<std::vector<double>> cov;               // [source][species]
  std::vector<std::vector<double>> baseline, baseline_sd;  // [source][species]; NaN = none
  std::vector<std::vector<double>> range_lo, range_hi;     // [source][species]: a grey range bar; NaN = none
  std::string range_label = "range over grid offsets";
  std::string y_label = "CoV of the number (or area) fraction";
  double reference = NAN;                                   // a horizontal line; NaN: none
  std::string reference_label;
};
std::string cov_chart_script(const CovChart& c, const std::string& png_name);

// A measured response against a swept parameter (the paper's Figs. 6 and 7): the points, the
// fitted trend, the target as a horizontal line and a check run's point.
struct TrendChart {
  std::string title, x_label, y_label;
  std::vector<double> x, y;                // measured points
  std::string points_label;
  std::vector<double> fit_x, fit_y;        // the fitted trend, sampled; empty: none
  std::string fit_label;
  double target = NAN;                     // NaN: none
  std::string target_label;
  double check_x = NAN, check_y = NAN;     // NaN: none
  std::string check_label;
  std::vector<double> y2;                  // a second quantity at the same x, on the right axis
  std::string y2_label, y2_axis_label;
};
std::string trend_chart_script(const TrendChart& c, const std::string& png_name);

}  // namespace report
