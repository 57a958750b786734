// Closest distance between two segments.
#include "geometry/segment_distance.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/segment_intersection.hpp"

namespace phigamma {
namespace {

double point_segment(const Eigen::Vector2d& e, const Segment& q) {
  const Eigen::Vector2d d = e - q.centre;
  const double s = std::clamp(d.dot(q.axis), -q.half_length, q.half_length);
  return (d - s * q.axis).norm();
}

}  // namespace

double segment_distance(const Segment& p, const Segment& q) {
  if (segments_intersect(p, q)) return 0.0;
  // Disjoint segments in 2D: the minimum is attained at an end point of one of them.
  return std::min({point_segment(p.end(1), q), point_segment(p.end(-1), q),
                   point_segment(q.end(1), p), point_segment(q.end(-1), p)});
}

}  // namespace phigamma
