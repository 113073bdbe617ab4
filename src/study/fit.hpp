// The calibration trend (the paper's Fig. 7): a least-squares polynomial through measured
// (value, angle) points, and the value at which it reaches a target, found only inside the
// measured range and only where the trend is monotone there.
#pragma once
#include <string>
#include <vector>

namespace study {

struct PolynomialFit {
  std::vector<double> coefficients;  // y = c0 + c1 x + c2 x^2 ...
  double r2 = 0;                     // coefficient of determination (1 when y has no spread)
  double rms_residual = 0;
  double operator()(double x) const;
  double slope(double x) const;
};

// degree 1 (a line) or 2; needs more points than coefficients for a meaningful r² (degree 1:
// >= 3 points, degree 2: >= 4) and that many distinct x. Throws InputError("--fit"/"--values").
PolynomialFit fit_polynomial(const std::vector<double>& x, const std::vector<double>& y, int degree);

struct TargetSolution {
  enum class Kind { found, below_range, above_range, flat, not_monotone } kind = Kind::flat;
  double x = 0;                      // when found
  double reached_lo = 0, reached_hi = 0;  // the fit's lowest and highest y over [x_lo, x_hi]
  std::string explanation;           // one sentence for a person, whatever the kind
};

// Where fit(x) = target for x in [x_lo, x_hi]. `flat`: the fit changes by less than
// `min_change` over the range (no value can be told from another); `not_monotone`: its slope
// changes sign inside the range (two values would give the target, or none clearly).
TargetSolution solve_for(const PolynomialFit& fit, double target, double x_lo, double x_hi, double min_change);

}  // namespace study
