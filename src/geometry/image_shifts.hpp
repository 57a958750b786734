// Enumeration of all periodic images of a separation vector within a cutoff, for any shear strain.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "geometry/box.hpp"

namespace phigamma {

/// One lattice shift (m1, m2) in the basis of Box (a1, a2 with the box's own gamma).
struct LatticeShift {
  int m1 = 0;
  int m2 = 0;
  friend bool operator==(const LatticeShift&, const LatticeShift&) = default;
  friend auto operator<=>(const LatticeShift&, const LatticeShift&) = default;
};

/// All shifts t = m1 a1 + m2 a2 with |d + t| < cutoff (MODEL.md section 2: *all* images, not
/// only the minimum image). Exact for any gamma: the search runs in the reduced basis
/// (gamma - round(gamma)), which changes the basis, not the lattice, and the result is expressed
/// in the box's own basis.
std::vector<LatticeShift> image_shifts(const Box& box, const Eigen::Vector2d& d, double cutoff);

/// The same shifts, in the same order, passed to f(LatticeShift) (no allocation: the pair
/// searches of small systems run at every step of the minimisers and the corrector).
template <class F>
void for_each_image_shift(const Box& box, const Eigen::Vector2d& d, double cutoff, F&& f) {
  const double L = box.L;
  const double k = std::round(box.gamma);
  const double g = box.gamma - k;  // reduced strain in [-1/2, 1/2]
  // Reduced basis b1 = a1, b2 = a2 - k a1 = (g L, L). Shift t = n1 b1 + n2 b2 = (n1 - k n2) a1 + n2 a2.
  const double c2 = cutoff * cutoff;
  const int n2_lo = static_cast<int>(std::ceil((-cutoff - d.y()) / L));
  const int n2_hi = static_cast<int>(std::floor((cutoff - d.y()) / L));
  for (int n2 = n2_lo; n2 <= n2_hi; ++n2) {
    const double dy = d.y() + n2 * L;
    const double rem = c2 - dy * dy;
    if (rem <= 0.0) continue;
    const double w = std::sqrt(rem);
    const double x0 = d.x() + n2 * g * L;
    const int n1_lo = static_cast<int>(std::ceil((-w - x0) / L));
    const int n1_hi = static_cast<int>(std::floor((w - x0) / L));
    for (int n1 = n1_lo; n1 <= n1_hi; ++n1) {
      const double dx = x0 + n1 * L;
      if (dx * dx + dy * dy < c2) f(LatticeShift{n1 - static_cast<int>(k) * n2, n2});
    }
  }
}

}  // namespace phigamma
