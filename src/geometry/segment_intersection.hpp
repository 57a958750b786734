// Exact test whether two segments intersect (CGAL exact predicates); flags crossed cores.
#pragma once

#include "geometry/segment_distance.hpp"

namespace phigamma {

/// True if the closed segments share a point, decided with CGAL's exact predicates (the
/// orientation tests are exact for the double-precision end points). Degenerate segments (l = 0)
/// are points. Crossed cores are a spurious local minimum of the contact model (MODEL.md section 5).
bool segments_intersect(const Segment& p, const Segment& q);

}  // namespace phigamma
