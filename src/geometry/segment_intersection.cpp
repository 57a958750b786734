// CGAL exact segment intersection predicate; the only translation unit that includes CGAL kernels.
#include "geometry/segment_intersection.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

namespace phigamma {

bool segments_intersect(const Segment& p, const Segment& q) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const auto P0 = p.end(-1), P1 = p.end(1), Q0 = q.end(-1), Q1 = q.end(1);
  const K::Point_2 a(P0.x(), P0.y()), b(P1.x(), P1.y()), c(Q0.x(), Q0.y()), e(Q1.x(), Q1.y());
  if (a == b && c == e) return a == c;
  if (a == b) return K::Segment_2(c, e).has_on(a);
  if (c == e) return K::Segment_2(a, b).has_on(c);
  return CGAL::do_intersect(K::Segment_2(a, b), K::Segment_2(c, e));
}

}  // namespace phigamma
