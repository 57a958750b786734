// The harmonic repulsive spring, paper Eq. (1): a contact law that never sees geometry.
#pragma once

namespace phigamma {

/// V(r) = (epsilon/2) (1 - r/sigma)^2 for r < sigma, else 0 (paper Eq. 1, MODEL.md section 3).
/// The `extended` variants drop the cut-off: they continue a contact smoothly past r = sigma, which
/// is what a frozen contact network (continuation engine) needs.
struct SpringLaw {
  double epsilon = 1.0;  ///< [epsilon]

  static bool is_active(double r, double sigma) { return r < sigma; }
  /// Energy [epsilon].
  double extended_energy(double r, double sigma) const {
    const double x = 1.0 - r / sigma;
    return 0.5 * epsilon * x * x;
  }
  /// V'(r) [epsilon / sigma_s]; negative in overlap (repulsive).
  double extended_slope(double r, double sigma) const { return -epsilon / sigma * (1.0 - r / sigma); }
  /// V''(r) [epsilon / sigma_s^2].
  double extended_curvature(double sigma) const { return epsilon / (sigma * sigma); }
};

}  // namespace phigamma
