#include "study/fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "core/error.hpp"

namespace study {

double PolynomialFit::operator()(double x) const {
  double y = 0, p = 1;
  for (double c : coefficients) y += c * p, p *= x;
  return y;
}

double PolynomialFit::slope(double x) const {
  double s = 0, p = 1;
  for (std::size_t k = 1; k < coefficients.size(); ++k) s += double(k) * coefficients[k] * p, p *= x;
  return s;
}

PolynomialFit fit_polynomial(const std::vector<double>& x, const std::vector<double>& y, int degree) {
  if (degree < 1 || degree > 2) throw core::InputError("--fit", "the trend is a line (linear) or a quadratic");
  if (x.size() != y.size()) throw core::InputError("--values", "as many angles as values are needed");
  const std::set<double> distinct(x.begin(), x.end());
  const std::size_t need = std::size_t(degree) + 2;
  if (distinct.size() < need)
    throw core::InputError("--values", std::string(degree == 1 ? "a line" : "a quadratic") + " fit needs at least " +
                                           std::to_string(need) + " distinct values (one more than it has coefficients, for r²)");
  const Eigen::Index n = Eigen::Index(x.size()), m = degree + 1;
  Eigen::MatrixXd a(n, m);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double p = 1;
    for (Eigen::Index k = 0; k < m; ++k) a(i, k) = p, p *= x[std::size_t(i)];
    b(i) = y[std::size_t(i)];
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  PolynomialFit f;
  f.coefficients.assign(c.data(), c.data() + m);
  double mean = 0;
  for (double v : y) mean += v;
  mean /= double(n);
  double ss_res = 0, ss_tot = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    ss_res += (y[i] - f(x[i])) * (y[i] - f(x[i]));
    ss_tot += (y[i] - mean) * (y[i] - mean);
  }
  f.r2 = ss_tot > 0 ? 1 - ss_res / ss_tot : 1;
  f.rms_residual = std::sqrt(ss_res / double(n));
  return f;
}

TargetSolution solve_for(const PolynomialFit& fit, double target, double x_lo, double x_hi, double min_change) {
  TargetSolution s;
  // sample the fit densely: exact for the line, and fine enough to bracket a quadratic's root
  constexpr int kSamples = 2000;
  std::vector<double> xs(kSamples + 1), ys(kSamples + 1);
  for (int i = 0; i <= kSamples; ++i) xs[i] = x_lo + (x_hi - x_lo) * i / kSamples, ys[i] = fit(xs[i]);
  s.reached_lo = *std::min_element(ys.begin(), ys.end());
  s.reached_hi = *std::max_element(ys.begin(), ys.end());
  char buf[400];
  if (s.reached_hi - s.reached_lo < min_change) {
    s.kind = TargetSolution::Kind::flat;
    std::snprintf(buf, sizeof buf,
                  "the trend is flat: it changes by %.2f over %g-%g, less than the %.2f the points scatter by or can resolve; "
                  "no value can be chosen (try a wider range of values or a larger heap)",
                  s.reached_hi - s.reached_lo, x_lo, x_hi, min_change);
    s.explanation = buf;
    return s;
  }
  const double s_lo = fit.slope(x_lo), s_hi = fit.slope(x_hi);
  if (s_lo * s_hi < 0) {
    s.kind = TargetSolution::Kind::not_monotone;
    std::snprintf(buf, sizeof buf,
                  "the trend is not monotone over %g-%g (its slope changes sign), so the target has no single value "
                  "(look at the points; try a narrower range or a linear fit)",
                  x_lo, x_hi);
    s.explanation = buf;
    return s;
  }
  if (target < s.reached_lo || target > s.reached_hi) {
    const bool rising = ys.back() > ys.front();
    const bool below = target < s.reached_lo;
    s.kind = below ? TargetSolution::Kind::below_range : TargetSolution::Kind::above_range;
    // where to look next: beyond the end of the range the trend heads towards the target
    const bool go_up = below != rising;
    std::snprintf(buf, sizeof buf, "the target %.2f is %s the range reached, %.2f-%.2f over values %g-%g; try values %s %g",
                  target, below ? "below" : "above", s.reached_lo, s.reached_hi, x_lo, x_hi, go_up ? "above" : "below",
                  go_up ? x_hi : x_lo);
    s.explanation = buf;
    return s;
  }
  for (int i = 0; i < kSamples; ++i)
    if ((ys[i] - target) * (ys[i + 1] - target) <= 0) {
      // refine inside the bracket by bisection
      double a = xs[i], b = xs[i + 1];
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (a + b);
        ((fit(a) - target) * (fit(mid) - target) <= 0 ? b : a) = mid;
      }
      s.kind = TargetSolution::Kind::found;
      s.x = 0.5 * (a + b);
      std::snprintf(buf, sizeof buf, "the trend reaches %.2f at %.4g", target, s.x);
      s.explanation = buf;
      return s;
    }
  s.kind = TargetSolution::Kind::flat;  // not reached: the range check above makes this unreachable
  s.explanation = "the target was not bracketed";
  return s;
}

}  // namespace study
