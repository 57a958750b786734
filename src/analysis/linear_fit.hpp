// Least-squares straight line y = a + b x (GSL), used for G = G0 + eta P along families.
#pragma once

#include <vector>

namespace phigamma {

struct LinearFit {
  bool valid = false;  ///< at least two distinct abscissae
  double intercept = 0, slope = 0;
  /// Standard errors from the residual scatter (gsl_fit_linear's covariance, which assumes unit
  /// weights scaled by the residual variance); 0 for exactly two points, NaN if not valid.
  double intercept_err = 0, slope_err = 0;
  int n = 0;
};

/// Unweighted fit over the finite (x, y) pairs.
LinearFit linear_fit(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace phigamma
