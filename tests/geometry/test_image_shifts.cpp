// Tests of src/geometry/image_shifts.cpp and box.cpp: all lattice images within a cutoff (brute force), wrapping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "geometry/box.hpp"
#include "geometry/image_shifts.hpp"

namespace phigamma {
namespace {

const double kGammas[] = {0.0, 0.3, 0.5, 0.9, 1.7, -2.4};

/// Brute force: every (m1, m2) in a box of indices far larger than any shift within the cutoff
/// (|m2| <= (cutoff + |d_y|)/L + 1, |m1| <= |m2 gamma| + (cutoff + |d_x|)/L + 1 < 40 here).
/// Shifts with |d + t| within `margin` of the cutoff are returned in `borderline`: there the two
/// computations may legitimately round differently.
std::set<LatticeShift> brute_force(const Box& box, const Eigen::Vector2d& d, double cutoff,
                                   double margin, std::set<LatticeShift>& borderline) {
  std::set<LatticeShift> out;
  const int M = 40;
  for (int m1 = -M; m1 <= M; ++m1) {
    for (int m2 = -M; m2 <= M; ++m2) {
      const double r = (d + box.shift(m1, m2)).norm();
      if (std::abs(r - cutoff) < margin) {
        borderline.insert({m1, m2});
      } else if (r < cutoff) {
        out.insert({m1, m2});
      }
    }
  }
  return out;
}

TEST(ImageShifts, EqualsBruteForceSearchForAnyStrain) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u(-1.0, 1.0), uc(0.0, 1.0);
  int n_checked = 0, n_borderline = 0, max_images = 0;
  for (double gamma : kGammas) {
    for (double L : {1.0, 3.7}) {
      const Box box{L, gamma};
      for (int trial = 0; trial < 300; ++trial) {
        // d anywhere within a few cells (unwrapped separations), cutoffs up to 3 L.
        const Eigen::Vector2d d(2.5 * L * u(rng), 2.5 * L * u(rng));
        const double cutoff = 3.0 * L * uc(rng);
        std::set<LatticeShift> borderline;
        const std::set<LatticeShift> expected = brute_force(box, d, cutoff, 1e-9 * L, borderline);
        const std::vector<LatticeShift> got = image_shifts(box, d, cutoff);
        // No duplicates.
        const std::set<LatticeShift> got_set(got.begin(), got.end());
        ASSERT_EQ(got_set.size(), got.size()) << "duplicate shifts, gamma = " << gamma;
        std::set<LatticeShift> got_clean;
        for (const LatticeShift& t : got_set) {
          if (!borderline.count(t)) got_clean.insert(t);
          // Every returned shift really is within the cutoff in the box's own basis.
          EXPECT_LT((d + box.shift(t.m1, t.m2)).norm(), cutoff + 1e-9 * L)
              << "gamma " << gamma << " shift (" << t.m1 << "," << t.m2 << ")";
        }
        ASSERT_EQ(got_clean, expected) << "gamma " << gamma << " L " << L << " d (" << d.x() << ","
                                       << d.y() << ") cutoff " << cutoff;
        n_borderline += static_cast<int>(borderline.size());
        max_images = std::max(max_images, static_cast<int>(got.size()));
        ++n_checked;
      }
    }
  }
  EXPECT_EQ(n_checked, 6 * 2 * 300);
  EXPECT_LE(n_borderline, 2);  // random d: essentially never on the cutoff circle
  EXPECT_GT(max_images, 20);   // cutoffs up to 3 L really produced many images
}

TEST(ImageShifts, CutoffIsStrictAndEmptyForZeroCutoff) {
  // |d + t| == cutoff exactly (dyadic numbers) is excluded: the condition is |d + t| < cutoff.
  const Box box{2.0, 0.5};
  const Eigen::Vector2d d(0.0, 0.0);
  const auto s = image_shifts(box, d, 2.0);  // a1 has length exactly 2
  EXPECT_EQ(s, (std::vector<LatticeShift>{LatticeShift{0, 0}}));
  EXPECT_TRUE(image_shifts(box, Eigen::Vector2d(0.3, 0.1), 0.0).empty());
  const auto s2 = image_shifts(box, d, 2.0 + 1e-12);
  EXPECT_EQ(std::set<LatticeShift>(s2.begin(), s2.end()),
            (std::set<LatticeShift>{{0, 0}, {1, 0}, {-1, 0}}));
}

TEST(ImageShifts, SameImageVectorsForGammaAndGammaPlusOne) {
  // gamma and gamma + k describe the same lattice: the set of image vectors d + t is the same,
  // only the indices change, (m1, m2) -> (m1 - k m2, m2).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double gamma : kGammas) {
    for (int k : {1, -1, 3}) {
      const Box a{1.3, gamma}, b{1.3, gamma + k};
      for (int trial = 0; trial < 50; ++trial) {
        const Eigen::Vector2d d(3 * u(rng), 3 * u(rng));
        const double cutoff = 3.9 * std::abs(u(rng));
        auto sa = image_shifts(a, d, cutoff);
        auto sb = image_shifts(b, d, cutoff);
        std::vector<LatticeShift> mapped;
        for (const auto& t : sa) mapped.push_back({t.m1 - k * t.m2, t.m2});
        std::sort(mapped.begin(), mapped.end());
        std::sort(sb.begin(), sb.end());
        EXPECT_EQ(mapped, sb);
        for (const auto& t : sb) {
          const Eigen::Vector2d va = d + a.shift(t.m1 + k * t.m2, t.m2);
          const Eigen::Vector2d vb = d + b.shift(t.m1, t.m2);
          EXPECT_LT((va - vb).norm(), 1e-12);
        }
      }
    }
  }
}

TEST(Box, WrapPutsPointsInThePrimaryCellByALatticeVector) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double gamma : kGammas) {
    for (double L : {1.0, 4.3}) {
      const Box box{L, gamma};
      for (int trial = 0; trial < 2000; ++trial) {
        const Eigen::Vector2d r(20 * L * u(rng), 20 * L * u(rng));
        const Eigen::Vector2d w = box.wrap(r);
        const Eigen::Vector2d f = box.fractional(w);
        ASSERT_GE(f.x(), -Box::edge_tolerance);
        ASSERT_LT(f.x(), 1.0 - Box::edge_tolerance);
        ASSERT_GE(f.y(), -Box::edge_tolerance);
        ASSERT_LT(f.y(), 1.0 - Box::edge_tolerance);
        EXPECT_EQ(box.cell_of(w), Eigen::Vector2i(0, 0));
        // r - w is a lattice vector: integer fractional coordinates.
        const Eigen::Vector2d m = box.fractional(r - w);
        EXPECT_NEAR(m.x(), std::round(m.x()), 1e-9);
        EXPECT_NEAR(m.y(), std::round(m.y()), 1e-9);
        // cell_of gives the same lattice vector.
        const Eigen::Vector2i c = box.cell_of(r);
        EXPECT_LT((r - box.shift(c.x(), c.y()) - w).norm(), 1e-9 * L);
        // Wrapping is idempotent.
        EXPECT_LT((box.wrap(w) - w).norm(), 1e-12 * L);
      }
    }
  }
}

// Regression: for a point on the left edge of a cell (e.g. r = (-2.45, -1.5), L = 1, gamma = 0.3)
// floor() of the fractional coordinate is exact but the subtracted result lands at f1 = -8e-17;
// cell_of now assigns points within edge_tolerance below an edge to the cell above.
TEST(Box, WrapPutsPointsOnCellEdgesInsideThePrimaryCell) {
  // Minimal reproducer.
  {
    const Box box{1.0, 0.3};
    const Eigen::Vector2d r(-2.45, -1.5);
    const Eigen::Vector2d f = box.fractional(box.wrap(r));
    EXPECT_GE(f.x(), -Box::edge_tolerance) << "wrap(-2.45, -1.5) has f1 = " << f.x();
    EXPECT_EQ(box.cell_of(box.wrap(r)), Eigen::Vector2i(0, 0));
  }
  // Sweep: points at (or within round-off of) the edges of the cell and of neighbouring cells.
  const double tiny[] = {0.0, 1e-17, -1e-17, 1e-300, -1e-300, 1e-16, -1e-16};
  int n_points = 0, n_outside = 0;
  for (double gamma : kGammas) {
    for (double L : {1.0, 2.8, 4.3}) {
      const Box box{L, gamma};
      for (int m1 = -2; m1 <= 2; ++m1) {
        for (int m2 = -2; m2 <= 2; ++m2) {
          for (double f1 : {0.0, 1.0, 0.5}) {
            for (double f2 : {0.0, 1.0, 0.5, 0.3}) {
              for (double e1 : tiny) {
                for (double e2 : tiny) {
                  const Eigen::Vector2d r = box.shift(m1, m2) + (f1 + e1) * box.a1() +
                                            (f2 + e2) * box.a2();
                  const Eigen::Vector2d f = box.fractional(box.wrap(r));
                  ++n_points;
                  const double lo = -Box::edge_tolerance, hi = 1.0 - Box::edge_tolerance;
                  n_outside += !(f.x() >= lo && f.x() < hi && f.y() >= lo && f.y() < hi &&
                                 box.cell_of(box.wrap(r)) == Eigen::Vector2i(0, 0));
                }
              }
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(n_outside, 0) << "of " << n_points << " points on or near cell edges";
}

}  // namespace
}  // namespace phigamma
