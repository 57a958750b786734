// Tests of src/protocols/initial_condition.cpp: overlap-free random sequential addition, bit-for-bit
// reproducibility from the seed, the requested packing fraction, and rejection of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "protocols/initial_condition.hpp"

namespace phigamma {
namespace {

struct Case {
  int N;
  double R;
};

class InitialConditionCase : public ::testing::TestWithParam<Case> {};

TEST_P(InitialConditionCase, OverlapFreeAtTheRequestedPackingFraction) {
  const Case c = GetParam();
  for (std::uint64_t seed : {1u, 7u, 12345u}) {
    const Packing p = random_initial_condition(c.N, c.R, seed);
    EXPECT_NO_THROW(validate(p));
    EXPECT_EQ(p.N(), c.N);
    EXPECT_EQ(p.shape, c.R == 1.0 ? Shape::disk : Shape::circulo_line);
    EXPECT_FALSE(has_overlaps(p)) << "seed " << seed;
    EXPECT_NEAR(packing_fraction(p), InitialConditionOptions{}.phi, 1e-14);
    // Centres inside the primary cell, angles in [-pi, pi).
    for (int i = 0; i < p.N(); ++i) {
      const Eigen::Vector2d f = p.box.fractional(p.centre(i));
      EXPECT_GE(f.minCoeff(), 0.0);
      EXPECT_LT(f.maxCoeff(), 1.0);
      EXPECT_GE(p.theta(i), -std::numbers::pi);
      EXPECT_LT(p.theta(i), std::numbers::pi);
    }
  }
}

TEST_P(InitialConditionCase, SameSeedGivesTheSameStateBitForBit) {
  const Case c = GetParam();
  const Packing a = random_initial_condition(c.N, c.R, 42);
  const Packing b = random_initial_condition(c.N, c.R, 42);
  const Packing d = random_initial_condition(c.N, c.R, 43);
  EXPECT_TRUE(a.q == b.q);
  EXPECT_EQ(a.box.L, b.box.L);
  EXPECT_EQ(a.box.gamma, b.box.gamma);
  EXPECT_TRUE(a.sigma == b.sigma);
  EXPECT_FALSE(a.q == d.q);
  // Different seeds differ in (essentially) every coordinate, not in one.
  int same = 0;
  for (int k = 0; k < a.q.size(); ++k) same += a.q[k] == d.q[k];
  EXPECT_LT(same, a.q.size() / 10 + 1);
}

TEST_P(InitialConditionCase, DenserStartAndSheared) {
  // The options are honoured: phi = 0.2 and a Lees-Edwards box at gamma = 0.4 (images of a sheared
  // box must be checked too).
  const Case c = GetParam();
  InitialConditionOptions opt;
  opt.phi = 0.2;
  opt.gamma = 0.4;
  const Packing p = random_initial_condition(c.N, c.R, 9, opt);
  EXPECT_NEAR(packing_fraction(p), 0.2, 1e-14);
  EXPECT_EQ(p.box.gamma, 0.4);
  EXPECT_FALSE(has_overlaps(p));
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (int N : {6, 16, 64})
    for (double R : {1.0, 1.5, 2.0}) out.push_back({N, R});
  return out;
}

INSTANTIATE_TEST_SUITE_P(AllShapes, InitialConditionCase, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return "N" + std::to_string(info.param.N) + "_R" +
                                  std::to_string(int(info.param.R * 100));
                         });

TEST(HasOverlaps, DetectsOverlapsIncludingOwnImages) {
  // Two disks 1.1 apart (sigma_01 = 1.2) overlap; 1.3 apart they do not.
  Packing p = make_bidisperse(2, 1.0, 20.0);
  p.set_centre(0, {5, 5});
  p.set_centre(1, {6.1, 5});
  EXPECT_TRUE(has_overlaps(p));
  p.set_centre(1, {6.3, 5});
  EXPECT_FALSE(has_overlaps(p));
  // Across the periodic boundary.
  p.set_centre(0, {0.2, 5});
  p.set_centre(1, {19.5, 5});
  EXPECT_TRUE(has_overlaps(p));
  // A rod longer than the box overlaps its own image (R = 4: large rod 2 l = 4.2 > L = 4).
  Packing r = make_bidisperse(2, 4.0, 4.0);
  r.set_centre(0, {1, 1});
  r.set_centre(1, {3, 3});
  r.set_theta(0, std::numbers::pi / 2);
  r.set_theta(1, 0.0);
  EXPECT_TRUE(has_overlaps(r));
  // Crossed rods (segments intersecting, no cap overlap needed).
  Packing x = make_bidisperse(2, 2.0, 50.0);
  x.set_centre(0, {10, 10});
  x.set_centre(1, {10, 10});
  x.set_theta(0, 0.0);
  x.set_theta(1, std::numbers::pi / 2);
  EXPECT_TRUE(has_overlaps(x));
}

TEST(InitialCondition, BadInputThrowsInvalidArgument) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(random_initial_condition(7, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(random_initial_condition(0, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(random_initial_condition(-4, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(random_initial_condition(1, 2.0, 1), std::invalid_argument);
  EXPECT_THROW(random_initial_condition(16, 0.5, 1), std::invalid_argument);
  EXPECT_THROW(random_initial_condition(16, -2.0, 1), std::invalid_argument);
  EXPECT_THROW(random_initial_condition(16, nan, 1), std::invalid_argument);
  EXPECT_THROW(random_initial_condition(16, std::numeric_limits<double>::infinity(), 1),
               std::invalid_argument);
  InitialConditionOptions bad;
  bad.phi = 0.0;
  EXPECT_THROW(random_initial_condition(16, 1.5, 1, bad), std::invalid_argument);
  bad.phi = 0.9;
  EXPECT_THROW(random_initial_condition(16, 1.5, 1, bad), std::invalid_argument);
}

TEST(InitialCondition, ImpossiblePlacementThrowsRuntimeError) {
  InitialConditionOptions opt;
  opt.max_attempts = 50;  // fewer attempts than particles: placement must fail, loudly
  EXPECT_THROW(random_initial_condition(64, 2.0, 1, opt), std::runtime_error);
}

}  // namespace
}  // namespace phigamma
