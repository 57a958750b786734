// Least-squares straight line with GSL.
#include "analysis/linear_fit.hpp"

#include <cmath>
#include <limits>

#include <gsl/gsl_fit.h>

namespace phigamma {

LinearFit linear_fit(const std::vector<double>& x, const std::vector<double>& y) {
  LinearFit f;
  f.intercept = f.slope = f.intercept_err = f.slope_err = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> xs, ys;
  for (std::size_t k = 0; k < x.size() && k < y.size(); ++k) {
    if (std::isfinite(x[k]) && std::isfinite(y[k])) {
      xs.push_back(x[k]);
      ys.push_back(y[k]);
    }
  }
  f.n = static_cast<int>(xs.size());
  if (f.n < 2) return f;
  bool distinct = false;
  for (double v : xs) distinct = distinct || v != xs.front();
  if (!distinct) return f;
  double c0, c1, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(xs.data(), 1, ys.data(), 1, xs.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  f.valid = true;
  f.intercept = c0;
  f.slope = c1;
  f.intercept_err = std::sqrt(std::max(cov00, 0.0));
  f.slope_err = std::sqrt(std::max(cov11, 0.0));
  return f;
}

}  // namespace phigamma
