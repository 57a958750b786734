// Exact (closest-point) distance between two line segments: the overlap test of two circulo-lines.
#pragma once

#include <Eigen/Core>

namespace phigamma {

/// A segment c + s u, s in [-l, l], with |u| = 1.
struct Segment {
  Eigen::Vector2d centre;
  Eigen::Vector2d axis;  ///< unit vector u
  double half_length = 0;
  Eigen::Vector2d end(int sign) const { return centre + sign * half_length * axis; }
};

/// Smallest distance between two segments (0 if they intersect). Two circulo-lines overlap iff this
/// is below sigma_ij; used for overlap-free initial conditions (MODEL.md section 5), not for forces.
double segment_distance(const Segment& p, const Segment& q);

}  // namespace phigamma
