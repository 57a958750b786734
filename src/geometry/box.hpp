// Square periodic box with Lees-Edwards (simple-shear) strain: the lattice of periodic images.
#pragma once

#include <Eigen/Core>

namespace phigamma {

/// Square periodic box of side L (units of sigma_s) with Lees-Edwards strain gamma (dimensionless).
/// The image lattice is spanned by a1 = (L, 0) and a2 = (gamma L, L) (MODEL.md section 2); gamma and
/// gamma + 1 give the same lattice. Image shifts are always expressed as integer combinations
/// m1 a1 + m2 a2 of *this* basis, so that they do not change when gamma varies continuously.
struct Box {
  double L = 1.0;      ///< side length [sigma_s]
  double gamma = 0.0;  ///< Lees-Edwards shear strain [1]

  double area() const { return L * L; }
  Eigen::Vector2d a1() const { return {L, 0.0}; }
  Eigen::Vector2d a2() const { return {gamma * L, L}; }
  /// Lattice vector m1 a1 + m2 a2.
  Eigen::Vector2d shift(int m1, int m2) const { return {(m1 + m2 * gamma) * L, m2 * L}; }
  /// Fractional (lattice) coordinates f of a point r = f1 a1 + f2 a2.
  Eigen::Vector2d fractional(const Eigen::Vector2d& r) const {
    const double f2 = r.y() / L;
    return {r.x() / L - gamma * f2, f2};
  }
  /// Fractional coordinates of wrapped points lie in [-edge_tolerance, 1 - edge_tolerance).
  static constexpr double edge_tolerance = 1e-12;
  /// Integer lattice indices (m1, m2) that bring r into the primary cell when subtracted.
  Eigen::Vector2i cell_of(const Eigen::Vector2d& r) const;
  /// r wrapped into the primary cell: r - shift(cell_of(r)), with cell_of(wrap(r)) == (0, 0).
  Eigen::Vector2d wrap(const Eigen::Vector2d& r) const;
};

}  // namespace phigamma
