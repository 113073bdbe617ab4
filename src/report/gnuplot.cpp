#include "report/gnuplot.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/process.hpp"

namespace report {

namespace {
// A gnuplot string literal holding `s` as data: letters and spaces as they are, every other
// byte as an octal escape inside double quotes. No backquote, '@', quote or backslash of the
// text ever stands in the script, so gnuplot has nothing to substitute or run; digits are
// escaped too, since gnuplot reads an escape like "\056" on into a digit after it; control
// characters (a newline would end the command) become spaces.
std::string string_literal(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == 0) continue;
    if (c < 0x20 || c == 0x7f) c = ' ';
    if (std::isalpha(c) || c == ' ') {
      out += static_cast<char>(c);
    } else {
      const char oct[] = {'\\', static_cast<char>('0' + (c >> 6)), static_cast<char>('0' + ((c >> 3) & 7)),
                          static_cast<char>('0' + (c & 7)), 0};
      out += oct;
    }
  }
  return out + "\"";
}
// A tic label is a format string to gnuplot: a '%' of the text must stand doubled.
std::string tic_label(const std::string& s) {
  std::string doubled;
  for (char c : s) doubled += c == '%' ? std::string("%%") : std::string(1, c);
  return string_literal(doubled);
}
// perceptually even, colour-blind safe (viridis control points)
const char* kViridis =
    "set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 '#fde725')\n";
const char* kColours[] = {"#4477aa", "#ee6677", "#228833", "#ccbb44", "#66ccee", "#aa3377", "#bbbbbb"};
}  // namespace

bool gnuplot_available() {
  return core::run_process({"gnuplot", "--version"}, {{}, "/dev/null", "/dev/null"}).ok();
}

std::string gnuplot_string(const std::string& text) { return string_literal(text); }

void run_gnuplot(const std::string& script, const std::filesystem::path& dir) {
  const auto file = dir / "plot.gp", log_file = dir / "gnuplot.log";
  std::ofstream(file) << script;
  // an argv, never a shell line: the folder's name is no command, whatever it holds
  const auto run = core::run_process({"gnuplot", "plot.gp"}, {dir, "/dev/null", log_file});
  std::ifstream log(log_file);
  std::stringstream msg;
  msg << log.rdbuf();
  log.close();
  std::filesystem::remove(file);
  std::filesystem::remove(log_file);
  if (!run.started) {
    if (!gnuplot_available()) throw core::RunError("gnuplot is not installed (apt-get install gnuplot-nox)");
    throw core::RunError("cannot run gnuplot in " + dir.string() + ": " + std::strerror(run.spawn_error));
  }
  if (!run.ok()) {
    // one line, as every segheap error: gnuplot's lines joined, the first 300 characters
    std::string m;
    for (char c : msg.str()) {
      if (c == '\n') {
        if (!m.empty() && m.back() != ' ') m += "; ";
      } else {
        m += c;
      }
    }
    while (!m.empty() && (m.back() == ' ' || m.back() == ';')) m.pop_back();
    if (m.empty()) m = run.signal ? "killed by signal " + std::to_string(run.signal) : "exit " + std::to_string(run.exit_code);
    throw core::RunError("gnuplot failed: " + m.substr(0, 300));
  }
}

std::string bin_map_script(const BinMap& m, const std::string& png_name) {
  int c0 = 0, c1 = 0, r1 = 0;
  for (std::size_t k = 0; k < m.col.size(); ++k) c0 = std::min(c0, m.col[k]), c1 = std::max(c1, m.col[k]), r1 = std::max(r1, m.row[k]);
  const double w = m.width_mm > 0 ? m.width_mm : (c1 + 1) * m.bin_mm, h = m.height_mm > 0 ? m.height_mm : (r1 + 1) * m.bin_mm;
  std::ostringstream s;
  const int px_w = 900, px_h = std::clamp(static_cast<int>(900 * h / w) + 120, 300, 1400);
  s << "set terminal pngcairo size " << px_w << "," << px_h << " font 'DejaVu Sans,11' noenhanced\n"
    << "set output " << string_literal(png_name) << "\n"
    << "set title " << string_literal(m.title) << "\n"
    << "set xlabel 'x from the left wall (mm)'\nset ylabel 'height above the floor (mm)'\n"
    << "set cblabel " << string_literal(m.colour_label) << "\nset cbrange [0:1]\n"
    << kViridis << "set size ratio -1\nset key top right\n"
    << "set xrange [0:" << w << "]\nset yrange [0:" << h << "]\n"
    << "set style fill solid 1.0 noborder\n";
  s << "$bins << EOD\n";
  for (std::size_t k = 0; k < m.col.size(); ++k)
    s << (m.col[k] + 0.5) * m.bin_mm << " " << (m.row[k] + 0.5) * m.bin_mm << " " << m.value[k] << "\n";
  s << "EOD\n";
  if (!m.surface_x_mm.empty()) {
    s << "$surface << EOD\n";
    for (std::size_t k = 0; k < m.surface_x_mm.size(); ++k) s << m.surface_x_mm[k] << " " << m.surface_z_mm[k] << "\n";
    s << "EOD\n";
  }
  const double half = m.bin_mm / 2;
  s << "plot $bins using 1:2:(" << half << "):(" << half << "):3 with boxxyerror fillcolor palette notitle";
  if (!m.surface_x_mm.empty()) s << ", \\\n     $surface using 1:2 with lines lw 2 lc rgb '#333333' title 'free surface'";
  s << "\n";
  return s.str();
}

std::string cov_chart_script(const CovChart& c, const std::string& png_name) {
  const std::size_t ns = c.species.size(), nb = c.sources.size();
  std::ostringstream s;
  s << "set terminal pngcairo size 1000,600 font 'DejaVu Sans,11' noenhanced\n"
    << "set output " << string_literal(png_name) << "\n"
    << "set title " << string_literal(c.title) << "\n"
    << "set ylabel " << string_literal(c.y_label) << "\nset yrange [0:*]\nset grid ytics\n"
    << "set style fill solid 0.85 border -1\nset boxwidth 0.8\nset key outside right top\n";
  s << "set xtics (";
  for (std::size_t i = 0; i < ns; ++i) s << (i ? ", " : "") << tic_label(c.species[i]) << " " << i * (nb + 1) + (nb - 1) / 2.0;
  s << ")\nset xrange [-1:" << ns * (nb + 1) - 1 << "]\n";
  for (std::size_t j = 0; j < nb; ++j) {
    s << "$src" << j << " << EOD\n";
    for (std::size_t i = 0; i < ns; ++i) {
      const double base = j < c.baseline.size() && i < c.baseline[j].size() ? c.baseline[j][i] : NAN;
      const double sd = j < c.baseline_sd.size() && i < c.baseline_sd[j].size() ? c.baseline_sd[j][i] : NAN;
      auto number = [](double v) { return std::isnan(v) ? std::string("NaN") : std::to_string(v); };  // (an absent species' CoV)
      const double lo = j < c.range_lo.size() && i < c.range_lo[j].size() ? c.range_lo[j][i] : NAN;
      const double hi = j < c.range_hi.size() && i < c.range_hi[j].size() ? c.range_hi[j][i] : NAN;
      s << i * (nb + 1) + j << " " << number(c.cov[j][i]) << " " << number(base) << " " << number(sd) << " "
        << number(lo) << " " << number(hi) << "\n";
    }
    s << "EOD\n";
  }
  s << "plot ";
  for (std::size_t j = 0; j < nb; ++j)
    s << (j ? ", \\\n     " : "") << "$src" << j << " using 1:2 with boxes lc rgb '" << kColours[j % std::size(kColours)]
      << "' title " << string_literal(c.sources[j]);
  auto any = [](const std::vector<std::vector<double>>& v) {
    for (const auto& row : v)
      for (double x : row)
        if (!std::isnan(x)) return true;
    return false;
  };
  if (any(c.range_lo))
    for (std::size_t j = 0; j < nb; ++j)
      s << ", \\\n     $src" << j << " using ($1+0.2):2:5:6 with yerrorbars pt 0 lw 2 lc rgb '#777777' "
        << (j ? "notitle" : "title " + string_literal(c.range_label));
  if (any(c.baseline))
    for (std::size_t j = 0; j < nb; ++j)
      s << ", \\\n     $src" << j << " using 1:3:4 with yerrorbars pt 2 ps 1.5 lw 2 lc rgb 'black' "
        << (j ? "notitle" : "title 'random mixture (±sd)'");
  if (!std::isnan(c.reference))
    s << ", \\\n     " << c.reference << " with lines dt 2 lw 2 lc rgb 'black' title " << string_literal(c.reference_label);
  s << "\n";
  return s.str();
}

std::string trend_chart_script(const TrendChart& c, const std::string& png_name) {
  std::ostringstream s;
  s << "set terminal pngcairo size 900,600 font 'DejaVu Sans,11' noenhanced\n"
    << "set output " << string_literal(png_name) << "\n"
    << "set title " << string_literal(c.title) << "\n"
    << "set xlabel " << string_literal(c.x_label) << "\nset ylabel " << string_literal(c.y_label) << "\n"
    << "set grid\nset key top left box opaque\nset offsets graph 0.05, graph 0.05, 0, 0\n";
  s << "$points << EOD\n";
  for (std::size_t i = 0; i < c.x.size(); ++i) s << c.x[i] << " " << c.y[i] << "\n";
  s << "EOD\n";
  std::vector<std::string> plots{"$points using 1:2 with points pt 7 ps 1.6 lc rgb '#4477aa' title " +
                                 string_literal(c.points_label)};
  if (!c.fit_x.empty()) {
    s << "$fit << EOD\n";
    for (std::size_t i = 0; i < c.fit_x.size(); ++i) s << c.fit_x[i] << " " << c.fit_y[i] << "\n";
    s << "EOD\n";
    plots.push_back("$fit using 1:2 with lines lw 2 lc rgb '#4477aa' title " + string_literal(c.fit_label));
  }
  if (!std::isnan(c.target)) {
    // the y range holds the target too (an arrow does not widen it)
    double lo = c.target, hi = c.target;
    for (const auto* v : {&c.y, &c.fit_y})
      for (double y : *v) lo = std::min(lo, y), hi = std::max(hi, y);
    if (!std::isnan(c.check_y)) lo = std::min(lo, c.check_y), hi = std::max(hi, c.check_y);
    const double pad = std::max(0.5, 0.1 * (hi - lo));
    s << "set yrange [" << lo - pad << ":" << hi + pad << "]\n";
    // across the whole plot, whatever the x range; the key entry comes from an empty curve
    s << "set arrow from graph 0, first " << c.target << " to graph 1, first " << c.target
      << " nohead dt 2 lw 2 lc rgb '#ee6677'\n";
    plots.push_back("NaN with lines dt 2 lw 2 lc rgb '#ee6677' title " + string_literal(c.target_label));
  }
  if (!std::isnan(c.check_x)) {
    s << "$check << EOD\n" << c.check_x << " " << c.check_y << "\nEOD\n";
    plots.push_back("$check using 1:2 with points pt 5 ps 2 lc rgb '#228833' title " + string_literal(c.check_label));
  }
  if (!c.y2.empty()) {
    s << "set y2label " << string_literal(c.y2_axis_label) << "\nset y2tics\nset ytics nomirror\nset y2range [0:*]\n$cost << EOD\n";
    for (std::size_t i = 0; i < c.y2.size() && i < c.x.size(); ++i) s << c.x[i] << " " << c.y2[i] << "\n";
    s << "EOD\n";
    plots.push_back("$cost using 1:2 axes x1y2 with linespoints pt 4 ps 1.4 dt 3 lc rgb '#aa3377' title " +
                    string_literal(c.y2_label));
  }
  s << "plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) s << (i ? ", \\\n     " : "") << plots[i];
  s << "\n";
  return s.str();
}

}  // namespace report
