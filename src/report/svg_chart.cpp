#include "report/svg_chart.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "report/html.hpp"

namespace report {
namespace {

const char* kColours[] = {"#4477aa", "#ee6677", "#228833", "#ccbb44", "#66ccee", "#aa3377", "#bbbbbb"};

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}
// as many decimals as the step needs (0.25 -> 2, 0.5 -> 1, 2.5 -> 1, 10 -> 0)
std::string tick_text(double v, double step) {
  int digits = 0;
  if (step < 1) {
    digits = static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
    const double m = step * std::pow(10.0, digits);
    if (std::abs(m - std::round(m)) > 1e-6) ++digits;
  } else if (std::abs(step - std::round(step)) > 1e-9) {
    digits = 1;
  }
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, std::abs(v) < step * 1e-9 ? 0.0 : v);
  return b;
}

struct Frame {
  double w = 760, h = 380, left = 72, right = 210, top = 40, bottom = 56;
  double x0() const { return left; }
  double x1() const { return w - right; }
  double y0() const { return h - bottom; }
  double y1() const { return top; }
};

void open_svg(std::ostringstream& s, const Frame& f, const std::string& title) {
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"chart\" viewBox=\"0 0 " << f.w << " " << f.h << "\" role=\"img\" aria-label=\""
    << html::escape(title) << "\">\n<title>" << html::escape(title) << "</title>\n"
    << "<text x=\"" << f.x0() << "\" y=\"22\" class=\"chart-title\">" << html::escape(title) << "</text>\n";
}

// the y axis: grid lines, ticks, labels; returns value -> pixel
template <class Y>
void y_axis(std::ostringstream& s, const Frame& f, const std::vector<double>& ticks, Y ypx, const std::string& label) {
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1;
  for (double t : ticks) {
    s << "<line x1=\"" << f.x0() << "\" x2=\"" << f.x1() << "\" y1=\"" << num(ypx(t)) << "\" y2=\"" << num(ypx(t))
      << "\" class=\"grid\"/>\n<text x=\"" << f.x0() - 6 << "\" y=\"" << num(ypx(t) + 4) << "\" class=\"tick\" text-anchor=\"end\">"
      << tick_text(t, step) << "</text>\n";
  }
  s << "<text transform=\"translate(18," << num((f.y0() + f.y1()) / 2) << ") rotate(-90)\" class=\"axis-label\" text-anchor=\"middle\">"
    << html::escape(label) << "</text>\n";
  s << "<rect x=\"" << f.x0() << "\" y=\"" << f.y1() << "\" width=\"" << f.x1() - f.x0() << "\" height=\"" << f.y0() - f.y1()
    << "\" class=\"frame\"/>\n";
}

void legend_entry(std::ostringstream& s, const Frame& f, int row, const std::string& swatch, const std::string& text) {
  const double x = f.x1() + 14, y = f.y1() + 6 + row * 20;
  s << "<g transform=\"translate(" << num(x) << "," << num(y) << ")\">" << swatch << "<text x=\"22\" y=\"10\" class=\"legend\">"
    << html::escape(text) << "</text></g>\n";
}

bool any_finite(const std::vector<std::vector<double>>& v) {
  for (const auto& r : v)
    for (double x : r)
      if (std::isfinite(x)) return true;
  return false;
}
double at(const std::vector<std::vector<double>>& v, std::size_t i, std::size_t j) {
  return i < v.size() && j < v[i].size() ? v[i][j] : NAN;
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int about) {
  // values no chart of fractions, CoVs or angles holds (a damaged file's 1e308) get a plain axis
  if (!std::isfinite(lo) || !std::isfinite(hi) || std::abs(lo) > 1e12 || std::abs(hi) > 1e12) lo = 0, hi = 1;
  if (!(hi > lo)) hi = lo + 1;
  const double raw = (hi - lo) / std::max(1, about);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  std::vector<double> t;  // integer multiples of the step, so 0.3 is 3 x 0.1 and not 0.1 + 0.1 + 0.1
  const auto k0 = static_cast<long long>(std::floor(lo / step + 1e-9)), k1 = static_cast<long long>(std::ceil(hi / step - 1e-9));
  for (long long k = k0; k <= std::max(k1, k0 + 1); ++k) t.push_back(static_cast<double>(k) * step);
  return t;
}

std::string svg_bars(const SvgBars& c) {
  Frame f;
  std::ostringstream s;
  open_svg(s, f, c.title);
  const std::size_t ng = c.groups.size(), ns = c.series.size();
  double top = 0;
  for (std::size_t i = 0; i < ns; ++i)
    for (std::size_t g = 0; g < ng; ++g)
      for (double v : {at(c.value, i, g), at(c.marker, i, g) + std::max(0.0, at(c.marker_sd, i, g)), at(c.hi, i, g)})
        if (std::isfinite(v)) top = std::max(top, v);
  if (std::isfinite(c.reference)) top = std::max(top, c.reference);
  const auto ticks = nice_ticks(0, top > 0 ? top * 1.05 : 1);
  const double ymax = ticks.back();
  auto ypx = [&](double v) { return f.y0() - (f.y0() - f.y1()) * std::clamp(v, 0.0, ymax) / ymax; };
  y_axis(s, f, ticks, ypx, c.y_label);
  const double group_w = (f.x1() - f.x0()) / std::max<std::size_t>(ng, 1);
  const double bar_w = group_w * 0.8 / std::max<std::size_t>(ns, 1);
  for (std::size_t g = 0; g < ng; ++g) {
    const double gx = f.x0() + g * group_w + group_w * 0.1;
    s << "<text x=\"" << num(f.x0() + (g + 0.5) * group_w) << "\" y=\"" << num(f.y0() + 20) << "\" class=\"tick\" text-anchor=\"middle\">"
      << html::escape(c.groups[g]) << "</text>\n";
    for (std::size_t i = 0; i < ns; ++i) {
      const double x = gx + i * bar_w, v = at(c.value, i, g);
      if (std::isfinite(v))
        s << "<rect x=\"" << num(x) << "\" y=\"" << num(ypx(v)) << "\" width=\"" << num(bar_w * 0.92) << "\" height=\""
          << num(f.y0() - ypx(v)) << "\" fill=\"" << kColours[i % std::size(kColours)] << "\" class=\"bar\"><title>"
          << html::escape(c.series[i] + ", " + c.groups[g]) << ": " << html::number(v) << "</title></rect>\n";
      const double cx = x + bar_w * 0.46;
      const double lo = at(c.lo, i, g), hi = at(c.hi, i, g);
      if (std::isfinite(lo) && std::isfinite(hi))
        s << "<path d=\"M" << num(cx + bar_w * 0.2) << " " << num(ypx(lo)) << "V" << num(ypx(hi)) << "M" << num(cx + bar_w * 0.12) << " "
          << num(ypx(lo)) << "h" << num(bar_w * 0.16) << "M" << num(cx + bar_w * 0.12) << " " << num(ypx(hi)) << "h"
          << num(bar_w * 0.16) << "\" class=\"range\"/>\n";
      const double m = at(c.marker, i, g), sd = at(c.marker_sd, i, g);
      if (std::isfinite(m)) {
        if (std::isfinite(sd))
          s << "<path d=\"M" << num(cx) << " " << num(ypx(m - sd)) << "V" << num(ypx(m + sd)) << "\" class=\"marker-sd\"/>\n";
        s << "<path d=\"M" << num(cx - bar_w * 0.3) << " " << num(ypx(m)) << "h" << num(bar_w * 0.6) << "\" class=\"marker\"/>\n";
      }
    }
  }
  if (std::isfinite(c.reference))
    s << "<line x1=\"" << f.x0() << "\" x2=\"" << f.x1() << "\" y1=\"" << num(ypx(c.reference)) << "\" y2=\"" << num(ypx(c.reference))
      << "\" class=\"reference\"/>\n";
  int row = 0;
  for (std::size_t i = 0; i < ns; ++i)
    legend_entry(s, f, row++, std::string("<rect width=\"16\" height=\"12\" fill=\"") + kColours[i % std::size(kColours)] + "\"/>",
                 c.series[i]);
  if (any_finite(c.marker))
    legend_entry(s, f, row++, "<path d=\"M0 6h16M8 0V12\" class=\"marker\"/>", c.marker_label);
  if (any_finite(c.lo)) legend_entry(s, f, row++, "<path d=\"M8 0V12M4 0h8M4 12h8\" class=\"range\"/>", c.range_label);
  if (std::isfinite(c.reference)) legend_entry(s, f, row++, "<path d=\"M0 6h16\" class=\"reference\"/>", c.reference_label);
  s << "</svg>\n";
  return s.str();
}

std::string svg_trend(const SvgTrend& c) {
  Frame f;
  std::ostringstream s;
  open_svg(s, f, c.title);
  double xl = 1e300, xh = -1e300, yl = 1e300, yh = -1e300;
  auto take = [&](double x, double y) {
    if (std::isfinite(x)) xl = std::min(xl, x), xh = std::max(xh, x);
    if (std::isfinite(y)) yl = std::min(yl, y), yh = std::max(yh, y);
  };
  for (std::size_t i = 0; i < c.x.size(); ++i) take(c.x[i], c.y[i]);
  for (std::size_t i = 0; i < c.fit_x.size(); ++i) take(c.fit_x[i], c.fit_y[i]);
  take(c.check_x, c.check_y);
  take(NAN, c.target);
  if (xl > xh) xl = 0, xh = 1;
  if (yl > yh) yl = 0, yh = 1;
  const double xpad = (xh - xl) * 0.05 + 1e-12, ypad = (yh - yl) * 0.08 + 1e-12;
  const auto yt = nice_ticks(yl - ypad, yh + ypad), xt = nice_ticks(xl - xpad, xh + xpad);
  const double ya = yt.front(), yb = yt.back(), xa = xt.front(), xb = xt.back();
  auto ypx = [&](double v) { return f.y0() - (f.y0() - f.y1()) * (v - ya) / (yb - ya); };
  auto xpx = [&](double v) { return f.x0() + (f.x1() - f.x0()) * (v - xa) / (xb - xa); };
  y_axis(s, f, yt, ypx, c.y_label);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1;
  for (double t : xt)
    s << "<text x=\"" << num(xpx(t)) << "\" y=\"" << num(f.y0() + 18) << "\" class=\"tick\" text-anchor=\"middle\">" << tick_text(t, xstep)
      << "</text>\n";
  s << "<text x=\"" << num((f.x0() + f.x1()) / 2) << "\" y=\"" << num(f.h - 12) << "\" class=\"axis-label\" text-anchor=\"middle\">"
    << html::escape(c.x_label) << "</text>\n";
  int row = 0;
  if (!c.fit_x.empty()) {
    s << "<path class=\"fit\" d=\"";
    for (std::size_t i = 0; i < c.fit_x.size(); ++i) s << (i ? "L" : "M") << num(xpx(c.fit_x[i])) << " " << num(ypx(c.fit_y[i]));
    s << "\"/>\n";
    legend_entry(s, f, row++, "<path d=\"M0 6h16\" class=\"fit\"/>", c.fit_label);
  }
  if (std::isfinite(c.target)) {
    s << "<line x1=\"" << f.x0() << "\" x2=\"" << f.x1() << "\" y1=\"" << num(ypx(c.target)) << "\" y2=\"" << num(ypx(c.target))
      << "\" class=\"reference\"/>\n";
    legend_entry(s, f, row++, "<path d=\"M0 6h16\" class=\"reference\"/>", c.target_label);
  }
  for (std::size_t i = 0; i < c.x.size(); ++i)
    if (std::isfinite(c.x[i]) && std::isfinite(c.y[i]))
      s << "<circle cx=\"" << num(xpx(c.x[i])) << "\" cy=\"" << num(ypx(c.y[i])) << "\" r=\"5\" class=\"point\"><title>" << html::number(c.x[i])
        << ", " << html::number(c.y[i], 2) << "</title></circle>\n";
  legend_entry(s, f, row++, "<circle cx=\"8\" cy=\"6\" r=\"5\" class=\"point\"/>", c.points_label);
  if (std::isfinite(c.check_x) && std::isfinite(c.check_y)) {
    s << "<path d=\"M" << num(xpx(c.check_x) - 6) << " " << num(ypx(c.check_y) - 6) << "l12 12m0 -12l-12 12\" class=\"check\"/>\n";
    legend_entry(s, f, row++, "<path d=\"M2 0l12 12m0 -12l-12 12\" class=\"check\"/>", c.check_label);
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace report
