// The steps off a saddle: by the objective (lowering_step), or past the nearest pair that blocks
// the mode (blocking_pair_step).
#include <gtest/gtest.h>

#include <cmath>

#include "minimize/saddle_step.hpp"
#include "model/packing.hpp"

namespace phigamma {
namespace {

// Two disks (sigma 1 and 1.4, contact distance 1.2) on the x axis of a large box, `gap` apart;
// moving by a takes disk 1 towards disk 0 by a * rate.
Packing two_disks(double gap) {
  Packing p = make_bidisperse(2, 1.0, 20.0);
  p.q << 5.0, 5.0, 5.0 + 1.2 + gap, 5.0;
  return p;
}

TEST(SaddleStep, LoweringTakesTheAmplitudeThatLowersTheObjectiveMost) {
  // A double well along the mode with its minimum at a = -0.01 (of the amplitudes tried).
  EXPECT_EQ(lowering_step([](double a) { return -a * a + 1e3 * std::pow(a, 4) + 1e-3 * a; }), -1e-2);
  // The + side on a tie.
  EXPECT_EQ(lowering_step([](double a) { return -a * a; }), 1e-1);
  // Nothing lower.
  EXPECT_TRUE(std::isnan(lowering_step([](double a) { return a * a; })));
}

TEST(SaddleStep, BlockingPairStepsPastTheNearestPairThatCloses) {
  const double gap = 4e-7;
  const Packing p = two_disks(gap);
  for (double rate : {1.0, 0.5, -0.8}) {
    auto moved = [&](double a) {
      Packing s = p;
      s.q[2] -= rate * a;
      return s;
    };
    const double a = blocking_pair_step(moved);
    // Closed where a * |rate| = gap, on the side that closes it, and stepped 1.5 times that far.
    EXPECT_NEAR(a, std::copysign(1.5 * gap / std::abs(rate), rate), 1e-6 * gap) << "rate " << rate;
  }
}

TEST(SaddleStep, BlockingPairIsNaNWithNoPairWithinReach) {
  const Packing p = two_disks(0.1);  // beyond the 1e-2 looked at
  auto moved = [&](double a) {
    Packing s = p;
    s.q[2] -= a;
    return s;
  };
  EXPECT_TRUE(std::isnan(blocking_pair_step(moved)));
}

TEST(SaddleStep, TakesTheLoweringStepFirstAndTheBlockingPairElse) {
  const double gap = 4e-7;
  const Packing p = two_disks(gap);
  auto moved = [&](double a) {
    Packing s = p;
    s.q[2] -= a;
    return s;
  };
  EXPECT_EQ(saddle_step([](double a) { return -a * a; }, moved), 1e-1);
  EXPECT_NEAR(saddle_step([](double a) { return a * a; }, moved), 1.5 * gap, 1e-6 * gap);
}

}  // namespace
}  // namespace phigamma
