// Crossed-core detection over all pair images.
#include "model/crossings.hpp"

#include <cmath>

#include "geometry/segment_intersection.hpp"
#include "model/neighbour_list.hpp"

namespace phigamma {

int crossed_segment_pairs(const Packing& p) {
  if (p.shape == Shape::disk) return 0;
  int n = 0;
  for (const PairImage& pi : find_pair_images(p, 0.0, PairSearch::automatic)) {
    auto seg = [&](int k, const Eigen::Vector2d& off) {
      return Segment{p.centre(k) + off, {std::cos(p.theta(k)), std::sin(p.theta(k))}, p.half_length[k]};
    };
    if (segments_intersect(seg(pi.i, Eigen::Vector2d::Zero()),
                           seg(pi.j, p.box.shift(pi.shift.m1, pi.shift.m2)))) {
      ++n;
    }
  }
  return n;
}

}  // namespace phigamma
