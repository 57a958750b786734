// Tests of src/protocols/compression.cpp: compression to a target pressure (issue 2, acceptance 5 for
// N = 6, 16 and N = 64 disks; the N = 64 circulo-lines are in test_compression_slow.cpp), isostaticity
// of N = 16 disk packings (acceptance 6), decompression, the pressure ladder and bad input.
#include <gtest/gtest.h>

#include <limits>
#include <numbers>
#include <stdexcept>

#include "model/affine.hpp"
#include "protocols/compression_checks.hpp"
#include "support/stored_states.hpp"

namespace phigamma {
namespace {

struct Case {
  int N;
  double R;
  double P;
};

class CompressionCase : public ::testing::TestWithParam<Case> {};

TEST_P(CompressionCase, ReachesTheTargetAtRoundOffForceBalance) {
  const Case c = GetParam();
  test::expect_valid_compression(c.N, c.R, c.P, 1);
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (int N : {6, 16})
    for (double R : {1.0, 2.0})
      for (double P : {1e-7, 1e-3}) out.push_back({N, R, P});
  out.push_back({64, 1.0, 1e-7});
  out.push_back({64, 1.0, 1e-3});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Acceptance5, CompressionCase, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return test::case_label(info.param.N, info.param.R, info.param.P);
                         });

TEST(Compression, DiskPackingsAtLowPressureAreIsostaticN16) { test::expect_disks_isostatic(16, 20); }

// Regression test. With src/minimize/relax.cpp of commit 359ff36 this run failed: one compression
// trial (Delta phi / phi = 1.56e-5 after halvings, at P = 1.002e-3) made relax() fail because Newton
// stagnated at max|g| = 1.58e-14, just above its force_tol 1e-14, on all three hand-over attempts,
// and compress_to_pressure gave up. (Pseudo-inverse Newton steps from the same FIRE state reach
// 1.3e-15; the Newton defect is Newton.ConvergesWhenTheHessianHasZeroModesBeyondTheGlobalTranslations.)
// It passes with the FIRE fall-back at the end of relax() in the working tree.
TEST(Compression, ConvergesForN16R15Seed2AtHighPressure) {
  const CompressionResult& c = test::jammed(16, 1.5, 1e-3, 2);
  EXPECT_TRUE(c.converged) << c.message;
  if (c.converged) test::expect_valid_compression(16, 1.5, 1e-3, 2);
}

// Regression test. With src/minimize/relax.cpp of commit c9bb994 this run failed ("FIRE did not
// converge within 2000000 iterations"): a trial at P ~ 7e-7 has a soft mode (eigenvalue 1.6e-13
// against 0.05 for the next) that carries the residual force, ~3.4e-13, down a very slightly
// tilted valley; FIRE lowered U by ~2e-17 per 20 000 iterations and the line search along the
// full force stopped after a tiny step, held by the stiff modes' residual. It passes with the
// slide along the soft modes between FIRE chunks (src/minimize/slides.cpp).
TEST(Compression, CirculoLinesReachLowPressureAlongASoftValleyN6R2Seed7) {
  test::expect_valid_compression(6, 2.0, 1e-7, 7);
}

// The trials of the tests below: N = 6, R = 2, seed 3 compressed from 1e-5 to 1e-3 in steps of
// Delta phi / phi = 1e-2, with no trial that may be discarded.
const Packing& soft_trials_start() {
  const CompressionResult& start = test::jammed(6, 2.0, 1e-5, 3);
  EXPECT_TRUE(start.converged) << start.message;
  return start.packing;
}

CompressionOptions soft_trials_options() {
  CompressionOptions o;
  o.dphi_over_phi = 1e-2;
  o.max_failed_relaxations = 0;
  return o;
}

/// c reached P_t within the protocol's tolerance at round-off force balance.
void expect_at_target(const CompressionResult& c, double P_t) {
  ASSERT_TRUE(c.converged) << c.message;
  EXPECT_TRUE(c.message.empty()) << c.message;
  EXPECT_LT(std::abs(c.pressure - P_t), 1e-5 * P_t);
  EXPECT_LT(test::max_residual(c.packing), 1e-13);
  EXPECT_NEAR(pressure_of(c.packing), c.pressure, 1e-12 * c.pressure);
}

// A trial whose relaxation fails is discarded like an overshoot (step halved), up to
// max_failed_relaxations times. Made to happen here by a FIRE budget of 30 iterations, which the
// larger trials of this run (N = 6, R = 2, seed 3, 1e-5 -> 1e-3 in steps of 1e-2) exceed and the
// halved ones do not. (N = 64, R = 2 at P = 1e-7: seeds 11 and 19 of the counting ensemble jam
// this way; their compressions failed at a trial just short of jamming, P ~ 0.9 P_t.)
TEST(Compression, DiscardsATrialWhoseRelaxationFailsAndHalvesTheStep) {
  CompressionOptions o = soft_trials_options();
  o.relax.fire.max_iterations = 30;
  o.trust_region_rescue = false;
  const CompressionResult strict = compress_to_pressure(soft_trials_start(), 1e-3, o);
  EXPECT_FALSE(strict.converged);
  EXPECT_NE(strict.message.find("FIRE did not converge"), std::string::npos) << strict.message;
  EXPECT_EQ(strict.failed_relaxations, 0);
  o.max_failed_relaxations = 3;
  const CompressionResult lenient = compress_to_pressure(soft_trials_start(), 1e-3, o);
  expect_at_target(lenient, 1e-3);
  EXPECT_GE(lenient.failed_relaxations, 1);
  EXPECT_LE(lenient.failed_relaxations, 3);
  EXPECT_GE(lenient.halvings, lenient.failed_relaxations);
}

// Past max_failed_relaxations, a trial whose FIRE fails is finished by trust-region Newton
// instead of ending the compression (the N = 64, R = 1.5 compressions that stalled at P0 =
// 1e-7). The same FIRE budget of 30 iterations as above, and no trial may be discarded.
TEST(Compression, FinishesAFailedRelaxationByTrustRegionOnceNoTrialMayBeDiscarded) {
  CompressionOptions o = soft_trials_options();
  o.relax.fire.max_iterations = 30;
  const CompressionResult c = compress_to_pressure(soft_trials_start(), 1e-3, o);
  expect_at_target(c, 1e-3);
  EXPECT_EQ(c.failed_relaxations, 0);
  EXPECT_GE(c.rescued_relaxations, 1);
}

// A trial that FIRE cannot finish but whose forces already balance, to 1e-4 of a pressure more
// than 10 % beyond the target, is an overshoot (halved, not counted as a failure); the trials
// short of the target that FIRE cannot finish are finished by the trust region. Made to happen
// on every trial by a FIRE tolerance it cannot reach (1e-30, no Newton): the N = 64, R = 1.5
// compressions that stalled so at P0 = 1e-7 in both ways.
TEST(Compression, TakesAStalledTrialFarBeyondTheTargetAsAnOvershoot) {
  CompressionOptions o = soft_trials_options();
  o.relax.use_newton = false;
  o.relax.fire.force_tol = 1e-30;
  o.relax.fire.max_iterations = 20000;
  const CompressionResult c = compress_to_pressure(soft_trials_start(), 1e-3, o);
  expect_at_target(c, 1e-3);
  EXPECT_EQ(c.failed_relaxations, 0);
  EXPECT_GE(c.stalled_overshoots, 1);
  EXPECT_GE(c.rescued_relaxations, 1);
  EXPECT_GE(c.halvings, c.stalled_overshoots);
  o.trust_region_rescue = false;
  const CompressionResult without = compress_to_pressure(soft_trials_start(), 1e-3, o);
  EXPECT_FALSE(without.converged);
  EXPECT_NE(without.message.find("FIRE did not converge"), std::string::npos) << without.message;
}

// A state whose family ends just below it: N = 16, R = 2 at P = 1.0002e-3, where the compression
// after a jump change of the pressure path of seed 4 (jammed at P = 1e-3) stopped, 41 halvings
// down to Delta phi / phi = 9e-16. Every decompression trial, however small, rearranges to
// P < 1e-3 (hexadecimal, exact).
Packing fold_above_target_state() {
  return test::stored_circulo_lines(
      2.0, 0x1.b77f13d21832cp+2, 0x1.969a0062a7ec3p-6,
      {
      0x1.9b5081ccc8629p+2, 0x1.8e0cba6db8ff8p+2, 0x1.0448c996afap-1, 0x1.4fad7cc4c9a0dp+0,
      0x1.c2c62d0f2866fp+2, 0x1.9264872697aeap+1, 0x1.5021c7f7dde11p+2, 0x1.3135ce934b1f7p+2,
      0x1.13378d6147c8bp-1, 0x1.78913c77ec1afp+1, 0x1.0b36cbb1e0103p+0, -0x1.4ce82c842f7cbp+1,
      0x1.eec32a2bff119p+2, 0x1.e9230bd23e6cfp+0, -0x1.1487328d3fc7dp+1, 0x1.18bd33b542a24p+2,
      0x1.b55a14b4530fap+0, 0x1.884fb042448e9p+0, 0x1.3e5bb07f89ae9p+1, 0x1.2c3af20782c46p+2,
      0x1.e13bfc4f795a6p+0, 0x1.d9cd7331cf3a1p+0, 0x1.972855aa01983p+0, 0x1.f58df1ee57a83p-1,
      0x1.8ca6c130fa167p+2, 0x1.280f361e30196p+1, 0x1.d6b58b20bea14p+1, 0x1.968f99cc5a5dep+1,
      -0x1.b409da5dbae65p-3, 0x1.1483e534e73e6p-1, 0x1.0c50cec1b6096p+2, 0x1.6212b7b9f9e09p+2,
      -0x1.4d3f895dd1f48p+1, 0x1.bf094099c08b7p+1, 0x1.91c2d8ac3b781p+1, -0x1.f63fa0824957p+0,
      0x1.6962890a9e78p+0, 0x1.c95272c1aad81p+1, 0x1.49ea9956c945cp+1, 0x1.69e655e9d066fp+2,
      0x1.ce92d60f275f4p+1, -0x1.4d77c3458ce03p+1, 0x1.74ad0c5b83abp+2, 0x1.1b45e256fb89bp-1,
      0x1.bef71e0a03f7bp+1, 0x1.e68d919ee238fp+2, 0x1.60347515c42e1p+2, 0x1.05353827d8d62p-1});
}

TEST(Compression, TurnsRoundWhereItsFamilyEndsBeforeTheTarget) {
  const Packing start = fold_above_target_state();
  ASSERT_GT(pressure_of(start), 1e-3);
  const CompressionResult r = compress_to_pressure(start, 1e-3);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_EQ(r.turns, 1);
  EXPECT_TRUE(r.message.empty()) << r.message;
  EXPECT_LT(std::abs(r.pressure - 1e-3), 1e-5 * 1e-3);
  EXPECT_LT(test::max_residual(r.packing), 1e-13);
  EXPECT_NEAR(pressure_of(r.packing), r.pressure, 1e-12 * r.pressure);
  std::printf("[ measured ] turn round: %ld trials, %ld halvings, phi %.9f -> %.9f\n", r.steps, r.halvings,
              packing_fraction(start), packing_fraction(r.packing));
}

TEST(Compression, DecompressesFromAboveTheTarget) {
  for (double R : {1.0, 2.0}) {
    SCOPED_TRACE("R = " + std::to_string(R));
    const CompressionResult& hi = test::jammed(16, R, 1e-3, 2);
    ASSERT_TRUE(hi.converged) << hi.message;
    const CompressionResult lo = compress_to_pressure(hi.packing, 1e-5);
    ASSERT_TRUE(lo.converged) << lo.message;
    EXPECT_LT(std::abs(pressure_of(lo.packing) - 1e-5) / 1e-5, 1e-5);
    EXPECT_LT(packing_fraction(lo.packing), packing_fraction(hi.packing));
    EXPECT_LT(test::max_residual(lo.packing), 1e-13);
    EXPECT_GT(lo.steps, 0);
  }
}

TEST(Compression, AlreadyAtTheTargetTakesNoStep) {
  const CompressionResult& a = test::jammed(16, 2.0, 1e-3, 2);
  ASSERT_TRUE(a.converged) << a.message;
  const CompressionResult b = compress_to_pressure(a.packing, 1e-3);
  ASSERT_TRUE(b.converged) << b.message;
  EXPECT_EQ(b.steps, 0);
  EXPECT_NEAR(packing_fraction(b.packing), packing_fraction(a.packing), 1e-12);
}

TEST(PressureLadder, EveryRungIsWithinToleranceAndPhiIncreases) {
  for (double R : {1.0, 1.5}) {
    SCOPED_TRACE("R = " + std::to_string(R));
    const std::vector<double> targets = log_spaced(1e-6, 1e-2, 5);
    const auto ladder = pressure_ladder(random_initial_condition(16, R, 4), targets);
    ASSERT_EQ(ladder.size(), targets.size());
    double phi_prev = 0;
    for (size_t k = 0; k < ladder.size(); ++k) {
      const CompressionResult& r = ladder[k];
      SCOPED_TRACE("rung " + std::to_string(k));
      ASSERT_TRUE(r.converged) << r.message;
      EXPECT_EQ(r.target, targets[k]);
      EXPECT_LT(std::abs(pressure_of(r.packing) - targets[k]) / targets[k], 1e-5);
      EXPECT_LT(test::max_residual(r.packing), 1e-13);
      EXPECT_EQ(crossed_segment_pairs(r.packing), 0);
      const double phi = packing_fraction(r.packing);
      EXPECT_GT(phi, phi_prev);
      phi_prev = phi;
    }
  }
}

TEST(PressureLadder, LogSpacedTargets) {
  const auto t = log_spaced(1e-7, 1e-2, 6);
  ASSERT_EQ(t.size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(t[k], std::pow(10.0, -7 + k), 1e-12 * t[k]);
  EXPECT_EQ(log_spaced(3e-5, 1e-2, 1), std::vector<double>{3e-5});
  EXPECT_THROW(log_spaced(1e-3, 1e-4, 3), std::invalid_argument);
  EXPECT_THROW(log_spaced(0.0, 1e-4, 3), std::invalid_argument);
  EXPECT_THROW(log_spaced(1e-5, 1e-4, 0), std::invalid_argument);
}

TEST(Compression, NonPositiveTargetThrows) {
  const Packing p = random_initial_condition(6, 1.0, 1);
  EXPECT_THROW(compress_to_pressure(p, 0.0), std::invalid_argument);
  EXPECT_THROW(compress_to_pressure(p, -1e-4), std::invalid_argument);
  EXPECT_THROW(compress_to_pressure(p, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(compress_to_pressure(p, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(Compression, RefusesAPackingWithCrossedCores) {
  // Two rods crossed perpendicularly at a common centre are a local minimum of the endpoint-sum
  // model (MODEL.md section 5) that compression cannot undo; the result must not be "converged".
  Packing p = random_initial_condition(6, 2.0, 3);
  p.set_centre(1, p.centre(0));
  p.set_theta(0, 0.3);
  p.set_theta(1, 0.3 + std::numbers::pi / 2);
  ASSERT_TRUE(has_crossed_segments(p));
  const CompressionResult r = compress_to_pressure(p, 1e-4);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.message.empty());
  std::printf("[ measured ] crossed start: converged %d, crossed pairs %d, message '%s'\n", r.converged,
              crossed_segment_pairs(r.packing), r.message.c_str());
}

}  // namespace
}  // namespace phigamma
