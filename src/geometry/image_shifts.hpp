// Enumeration of all periodic images of a separation vector within a cutoff, for any shear strain.
#pragma once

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

}  // namespace phigamma
