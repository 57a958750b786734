// Tests of src/geometry/segment_intersection.cpp and segment_distance.cpp: exact predicate cases, distance vs sampling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <utility>

#include "geometry/segment_distance.hpp"
#include "geometry/segment_intersection.hpp"

namespace phigamma {
namespace {

/// Segment from its two end points (the end points of axis-aligned or dyadic examples are exact).
Segment from_ends(Eigen::Vector2d a, Eigen::Vector2d b) {
  const Eigen::Vector2d c = 0.5 * (a + b);
  const double len = (b - a).norm();
  Segment s;
  s.centre = c;
  s.axis = len > 0 ? Eigen::Vector2d((b - a) / len) : Eigen::Vector2d(1.0, 0.0);
  s.half_length = 0.5 * len;
  return s;
}

Segment point(Eigen::Vector2d a) { return {a, {1.0, 0.0}, 0.0}; }

/// Both orders, and both orientations of each axis, must agree.
void expect_intersect(const Segment& p, const Segment& q, bool expected) {
  Segment pf = p, qf = q;
  pf.axis = -p.axis;
  qf.axis = -q.axis;
  EXPECT_EQ(segments_intersect(p, q), expected);
  EXPECT_EQ(segments_intersect(q, p), expected);
  EXPECT_EQ(segments_intersect(pf, q), expected);
  EXPECT_EQ(segments_intersect(p, qf), expected);
}

TEST(SegmentIntersection, CrossingSegments) {
  expect_intersect(from_ends({0, 0}, {1, 1}), from_ends({0, 1}, {1, 0}), true);
  expect_intersect(from_ends({-1, 0}, {1, 0}), from_ends({0, -1}, {0, 1}), true);
  // Crossing near one end of each.
  expect_intersect(from_ends({0, 0}, {4, 0}), from_ends({3.75, -0.25}, {3.75, 2}), true);
}

TEST(SegmentIntersection, TouchingAtAnEndIsAnIntersection) {
  // End to end (L shape), end on the interior (T shape), and a tiny gap (exactly decided).
  expect_intersect(from_ends({0, 0}, {1, 0}), from_ends({1, 0}, {1, 1}), true);
  expect_intersect(from_ends({0, 0}, {1, 0}), from_ends({0.5, 0}, {0.5, 1}), true);
  const double gap = std::ldexp(1.0, -40);
  const Segment above{{0.5, gap + 0.5}, {0.0, 1.0}, 0.5};  // end points (0.5, 2^-40), (0.5, 1 + 2^-40)
  ASSERT_EQ(above.end(-1), Eigen::Vector2d(0.5, gap));
  expect_intersect(from_ends({0, 0}, {1, 0}), above, false);
  const double right = std::nextafter(1.0, 2.0);
  expect_intersect(from_ends({0, 0}, {1, 0}), from_ends({right, 0}, {right, 1}), false);
  // A slanted segment with exactly representable end points +/-(1.5, 2): the point (0.75, 1) is on
  // it, one ulp above or below is not.
  const Segment slanted{{0.0, 0.0}, {0.6, 0.8}, 2.5};
  ASSERT_EQ(slanted.end(1), Eigen::Vector2d(1.5, 2.0));
  ASSERT_EQ(slanted.end(-1), Eigen::Vector2d(-1.5, -2.0));
  expect_intersect(slanted, from_ends({0.75, 1.0}, {0.75, 3.0}), true);
  expect_intersect(slanted, point({0.75, 1.0}), true);
  expect_intersect(slanted, point({0.75, std::nextafter(1.0, 2.0)}), false);
  expect_intersect(slanted, point({0.75, std::nextafter(1.0, 0.0)}), false);
  expect_intersect(slanted, point({1.5, 2.0}), true);
  expect_intersect(slanted, point({3.0, 4.0}), false);  // on the line, beyond the end
}

TEST(SegmentIntersection, CollinearAndParallel) {
  // Collinear overlapping, contained, sharing one end point, disjoint (x and y axes).
  expect_intersect(from_ends({0, 0}, {1, 0}), from_ends({0.5, 0}, {1.5, 0}), true);
  expect_intersect(from_ends({0, 0}, {2, 0}), from_ends({0.5, 0}, {1, 0}), true);
  expect_intersect(from_ends({0, -1}, {0, 1}), from_ends({0, -0.25}, {0, 0.5}), true);
  expect_intersect(from_ends({0, 0}, {1, 0}), from_ends({1, 0}, {3, 0}), true);
  expect_intersect(from_ends({0, 0}, {1, 0}), from_ends({1.5, 0}, {2.5, 0}), false);
  expect_intersect(from_ends({0, 0}, {0, 1}), from_ends({0, 1.5}, {0, 2}), false);
  const Segment beyond{{1.5 + std::ldexp(1.0, -40), 0.0}, {1.0, 0.0}, 0.5};  // starts at 1 + 2^-40
  ASSERT_EQ(beyond.end(-1), Eigen::Vector2d(1.0 + std::ldexp(1.0, -40), 0.0));
  expect_intersect(from_ends({0, 0}, {1, 0}), beyond, false);
  // Parallel, disjoint (also at the smallest representable offset).
  expect_intersect(from_ends({0, 0}, {1, 0}), from_ends({0, 0.25}, {1, 0.25}), false);
  const double tiny = std::numeric_limits<double>::denorm_min();
  const Segment lifted{{0.5, tiny}, {1.0, 0.0}, 0.5};
  ASSERT_EQ(lifted.end(1), Eigen::Vector2d(1.0, tiny));
  expect_intersect(from_ends({0, 0}, {1, 0}), lifted, false);
}

TEST(SegmentIntersection, PointsAgainstSegmentsAndPoints) {
  const Segment s = from_ends({0, 0}, {1, 0});
  expect_intersect(point({0.25, 0}), s, true);
  expect_intersect(point({0, 0}), s, true);
  expect_intersect(point({1, 0}), s, true);
  expect_intersect(point({1.25, 0}), s, false);  // on the line, beyond the end
  expect_intersect(point({0.25, 0.5}), s, false);
  expect_intersect(point({0.25, std::nextafter(0.0, 1.0)}), s, false);
  expect_intersect(point({0.5, 0.5}), point({0.5, 0.5}), true);
  expect_intersect(point({0.5, 0.5}), point({0.5, std::nextafter(0.5, 1.0)}), false);
  EXPECT_EQ(segment_distance(point({0.25, 0.5}), s), 0.5);
  EXPECT_EQ(segment_distance(point({1.25, 0}), s), 0.25);
  EXPECT_EQ(segment_distance(point({0.25, 0}), s), 0.0);
  EXPECT_DOUBLE_EQ(segment_distance(point({0, 0}), point({3, 4})), 5.0);
}

/// Distance from a point to a segment, written out independently of the library.
double point_to_segment(const Eigen::Vector2d& e, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0 ? (e - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (e - (a + t * ab)).norm();
}

/// Dense sampling of both segments (n + 1 points each, end points included), each sample against
/// the other segment: an upper bound on the distance that exceeds it by at most half the sample
/// spacing (the distance to a convex set is 1-Lipschitz).
double sampled_distance(const Segment& p, const Segment& q, int n) {
  double best = 1e300;
  for (const auto& [s, o] : {std::pair{p, q}, std::pair{q, p}}) {
    const Eigen::Vector2d a = o.end(-1), b = o.end(1);
    for (int k = 0; k <= n; ++k) {
      const double x = -s.half_length + 2.0 * s.half_length * k / n;
      best = std::min(best, point_to_segment(s.centre + x * s.axis, a, b));
    }
  }
  return best;
}

TEST(SegmentDistance, MatchesDenseSamplingOnRandomSegments) {
  std::mt19937_64 rng(314159);
  std::uniform_real_distribution<double> u(-1.0, 1.0), ul(0.0, 1.0);
  const int n = 2000;
  int n_intersecting = 0, n_disjoint = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    auto random_segment = [&]() {
      const double t = std::numbers::pi * u(rng);
      // Some points and some very short segments among them.
      const double l = trial % 10 == 0 ? 0.0 : (trial % 10 == 1 ? 1e-3 * ul(rng) : ul(rng));
      return Segment{{1.5 * u(rng), 1.5 * u(rng)}, {std::cos(t), std::sin(t)}, l};
    };
    const Segment p = random_segment(), q = random_segment();
    const double d = segment_distance(p, q);
    const double ds = sampled_distance(p, q, n);
    const double resolution = 2.0 * std::max(p.half_length, q.half_length) / n;
    ASSERT_GE(d, 0.0);
    EXPECT_LE(d, ds + 1e-12) << "trial " << trial;                  // distance is a minimum
    EXPECT_LE(ds - d, 0.5 * resolution + 1e-12) << "trial " << trial;  // and it is attained
    EXPECT_EQ(segment_distance(q, p), d);
    if (segments_intersect(p, q)) {
      ++n_intersecting;
      EXPECT_EQ(d, 0.0);
    } else {
      ++n_disjoint;
      EXPECT_GT(d, 0.0);
      // Disjoint segments in 2D: the sampled minimum (end points included) is exact.
      EXPECT_NEAR(ds, d, 1e-12) << "trial " << trial;
    }
  }
  EXPECT_GT(n_intersecting, 40);
  EXPECT_GT(n_disjoint, 100);
}

TEST(SegmentDistance, IsZeroForCrossingAndTouchingSegments) {
  std::mt19937_64 rng(2718);
  std::uniform_real_distribution<double> u(-1.0, 1.0), ul(0.05, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    // Two segments through a common point x, each with x strictly inside.
    const Eigen::Vector2d x(u(rng), u(rng));
    const double t1 = std::numbers::pi * u(rng), t2 = std::numbers::pi * u(rng);
    const Eigen::Vector2d u1(std::cos(t1), std::sin(t1)), u2(std::cos(t2), std::sin(t2));
    const double l1 = ul(rng), l2 = ul(rng);
    const double s1 = 0.9 * l1 * u(rng), s2 = 0.9 * l2 * u(rng);
    const Segment p{x - s1 * u1, u1, l1}, q{x - s2 * u2, u2, l2};
    EXPECT_TRUE(segments_intersect(p, q)) << "trial " << trial;
    EXPECT_EQ(segment_distance(p, q), 0.0);
  }
  EXPECT_EQ(segment_distance(from_ends({0, 0}, {1, 0}), from_ends({1, 0}, {1, 1})), 0.0);
  EXPECT_EQ(segment_distance(from_ends({0, 0}, {1, 0}), from_ends({0.5, 0}, {1.5, 0})), 0.0);
  EXPECT_DOUBLE_EQ(segment_distance(from_ends({0, 0}, {1, 0}), from_ends({0.25, 0.3}, {0.75, 0.3})), 0.3);
  EXPECT_DOUBLE_EQ(segment_distance(from_ends({0, 0}, {1, 0}), from_ends({1.5, 0}, {2.5, 0})), 0.5);
}

}  // namespace
}  // namespace phigamma
