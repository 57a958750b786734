// Exact enumeration of lattice images within a cutoff.
#include "geometry/image_shifts.hpp"

namespace phigamma {

std::vector<LatticeShift> image_shifts(const Box& box, const Eigen::Vector2d& d, double cutoff) {
  std::vector<LatticeShift> out;
  for_each_image_shift(box, d, cutoff, [&](const LatticeShift& t) { out.push_back(t); });
  return out;
}

}  // namespace phigamma
