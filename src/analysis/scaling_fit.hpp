// The scaling form of the mean shear modulus, <G>(P) = G0 + b P^chi / (1 + c P^(chi - beta)) (seed
// paper Sec. III C), and its c = 0 form G0 + b P^chi, fitted by GSL nonlinear least squares.
#pragma once

#include <string>
#include <vector>

namespace phigamma {

struct ScalingFit {
  bool valid = false;
  bool crossover = true;  ///< the full form (c, beta fitted); false: the c = 0 form
  /// Parameters, and their standard errors from the covariance of the fit (scaled by chi^2 / dof
  /// when no data errors are given). c and beta are NaN in the c = 0 form.
  double G0 = 0, b = 0, chi = 0, c = 0, beta = 0;
  double G0_err = 0, b_err = 0, chi_err = 0, c_err = 0, beta_err = 0;
  double chi2 = 0;  ///< sum of squared weighted residuals
  int n = 0;        ///< data points used
  std::string message;
};

/// The model at P.
double scaling_form(double P, double G0, double b, double chi, double c, double beta);

/// Fit over the points with finite P > 0 and finite G. Residuals are weighted by 1 / G_err[i] if
/// G_err is given (same length), else by 1 / |G[i]| (relative residuals: the data span decades).
/// b, c and chi - beta are fitted as logarithms (so b, c > 0 and chi > beta: P^chi is the low-
/// pressure branch, P^beta the high-pressure one, as in the paper); a grid of starts in (c, chi,
/// beta) is tried and the converged fit of least chi^2 is kept.
ScalingFit fit_scaling(const std::vector<double>& P, const std::vector<double>& G, bool crossover,
                       const std::vector<double>& G_err = {});

}  // namespace phigamma
