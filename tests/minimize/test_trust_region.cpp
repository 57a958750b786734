// Tests of src/minimize/trust_region.cpp on functions whose minima are known.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "minimize/trust_region.hpp"

namespace phigamma {
namespace {

Eigen::MatrixXd no_gauge(int n) { return Eigen::MatrixXd(n, 0); }

// f = -x^2/2 + x^4/4 + y^2: a saddle at the origin, minima at (+-1, 0). From (0, 0.5) the
// gradient has no x component, so only the negative curvature can take the iterate off the line
// x = 0 (the hard case of the model problem).
TEST(TrustRegion, LeavesASaddleAlongItsNegativeCurvature) {
  const DenseObjective f = [](const Eigen::VectorXd& v, DenseEvaluation& e) {
    const double x = v[0], y = v[1];
    e.value = -0.5 * x * x + 0.25 * x * x * x * x + y * y;
    e.gradient = Eigen::Vector2d(-x + x * x * x, 2 * y);
    e.hessian = Eigen::Matrix2d{{-1 + 3 * x * x, 0}, {0, 2}};
  };
  Eigen::VectorXd v = Eigen::Vector2d(0.0, 0.5);
  const TrustRegionResult r = trust_region_minimize(f, v, no_gauge(2));
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(std::abs(v[0]), 1.0, 1e-12);
  EXPECT_NEAR(v[1], 0.0, 1e-12);
  EXPECT_NEAR(r.value, -0.25, 1e-15);
  EXPECT_NEAR(r.min_eigenvalue, 2.0, 1e-9);
}

TEST(TrustRegion, MinimisesTheRosenbrockFunction) {
  const DenseObjective f = [](const Eigen::VectorXd& v, DenseEvaluation& e) {
    const double x = v[0], y = v[1];
    e.value = (1 - x) * (1 - x) + 100 * (y - x * x) * (y - x * x);
    e.gradient = Eigen::Vector2d(-2 * (1 - x) - 400 * x * (y - x * x), 200 * (y - x * x));
    e.hessian = Eigen::Matrix2d{{2 - 400 * (y - 3 * x * x), -400 * x}, {-400 * x, 200}};
  };
  Eigen::VectorXd v = Eigen::Vector2d(-1.2, 1.0);
  TrustRegionOptions o;
  o.initial_radius = 0.1;
  o.max_radius = 1.0;
  const TrustRegionResult r = trust_region_minimize(f, v, no_gauge(2), o);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(v[0], 1.0, 1e-10);
  EXPECT_NEAR(v[1], 1.0, 1e-10);
  EXPECT_LT(r.iterations, 200);
}

// A valley too flat for its energy drop to be seen: f = C + a x - c x^2/2 + k x^4/4 + y^2/2 with
// a residual force a = 3e-12 and round-off noise of 1e-13 in the value (declared as roundoff),
// above the drop of each step of the descent (~3e-12 over |x| ~ 1.5, at most 3e-13 per step of
// 0.1). Along the descent the gradient first grows (a + c |x| - k |x|^3), so judging steps by a
// drop of max |gradient| alone rejects them all and the trust region collapses; the gradient
// matches the model's, and steps are accepted and grow.
TEST(TrustRegion, CreepsAlongAValleyWhoseEnergyDropIsBelowTheRoundoff) {
  constexpr double a = 3e-12, c = 1e-13, k = 1e-12, noise = 1e-13;
  int evaluations = 0;
  const DenseObjective f = [&](const Eigen::VectorXd& v, DenseEvaluation& e) {
    ++evaluations;
    const double x = v[0], y = v[1];
    e.value = 1.0 + a * x - 0.5 * c * x * x + 0.25 * k * x * x * x * x + 0.5 * y * y +
              noise * std::sin(1e6 * x + 3e5 * y);
    e.roundoff = noise;
    e.gradient = Eigen::Vector2d(a - c * x + k * x * x * x, y);
    e.hessian = Eigen::Matrix2d{{-c + 3 * k * x * x, 0}, {0, 1}};
  };
  Eigen::VectorXd v = Eigen::Vector2d(0.0, 1e-3);
  const TrustRegionResult r = trust_region_minimize(f, v, no_gauge(2));
  ASSERT_TRUE(r.converged) << r.message;
  // At the minimum a - c x + k x^3 = 0 (x = -1.46536), to the gradient tolerance 1e-14.
  const double x = v[0];
  EXPECT_LT(std::abs(a - c * x + k * x * x * x), 1e-14);
  EXPECT_NEAR(x, -1.46536, 2e-3);
  EXPECT_NEAR(v[1], 0.0, 1e-14);
  EXPECT_LT(r.iterations, 100);
  std::printf("[ measured ] flat valley: x = %.9f in %d iterations (%d evaluations)\n", x, r.iterations, evaluations);
}

// Round-off-like noise in [-1, 1], a deterministic function of (a, b, i).
double hashed_noise(double a, double b, int i) {
  std::uint64_t h = std::bit_cast<std::uint64_t>(a) ^ (std::bit_cast<std::uint64_t>(b) * 0x9E3779B97F4A7C15ULL) ^
                    (static_cast<std::uint64_t>(i) << 32);
  h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ULL;  // splitmix64 finaliser
  h = (h ^ (h >> 27)) * 0x94D049BB133111EBULL;
  h ^= h >> 31;
  return 2.0 * static_cast<double>(h >> 11) / 9007199254740992.0 - 1.0;
}

// A slider against a wall, with a gradient whose round-off is as large as its force (N = 64,
// R = 1.5, seed 28 at P = 4e-8: an axial force of 2.4e-14 pushes one capsule along its parallel
// neighbour towards a contact 1e-8 away, and the gradient carries ~3e-14 of round-off):
// f = -s x0 + (x0 - w)^2 / 2 for x0 > w, plus sum of x_i^2 / 2 over 59 stiff coordinates, with
// s = 3e-14, w = 1e-8, and noise of up to 2e-15 in each gradient component. The energy drop of
// the steps that reach the wall (< s w) is far below the value's round-off, so the steps are
// judged by the gradient; max |gradient| is the slider's force, which does not drop along the
// slide, and the gradient differs from the model's by the noise. Without the declared gradient
// round-off every step but those the noise happens to favour is rejected, and the iterate never
// reaches the wall.
TEST(TrustRegion, SlidesToAWallUnderAForceAtTheGradientRoundoff) {
  constexpr int n = 60;
  constexpr double s = 3e-14, w = 1e-8, noise = 2e-15;
  const DenseObjective f = [&](const Eigen::VectorXd& v, DenseEvaluation& e) {
    const double x0 = v[0], past = std::max(0.0, x0 - w);
    e.value = 1e-13 - s * x0 + 0.5 * past * past + 0.5 * v.tail(n - 1).squaredNorm();
    e.roundoff = 1e-20;
    e.gradient = v;
    e.gradient[0] = -s + past;
    for (int i = 0; i < n; ++i) e.gradient[i] += noise * hashed_noise(x0, v[i], i);
    e.gradient_roundoff = noise * std::sqrt(static_cast<double>(n));
    e.hessian = Eigen::MatrixXd::Identity(n, n);
    e.hessian(0, 0) = x0 > w ? 1.0 : 0.0;
  };
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  const TrustRegionResult r = trust_region_minimize(f, v, no_gauge(n));
  ASSERT_TRUE(r.converged) << r.message << " at x0 = " << v[0];
  EXPECT_NEAR(v[0], w + s, 1e-14);  // at the wall, pressed into it by s
  EXPECT_LT(v.tail(n - 1).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT(r.iterations, 300);
  std::printf("[ measured ] slider at the gradient round-off: %d iterations\n", r.iterations);
}

// A slider far from its wall, in a packing with rattlers (N = 64, R = 1.5, seeds 17 and 62: a
// capsule pushed along its axis by 1.5e-14 slides ~1e-3 to its wall, among rattlers, with
// a gradient whose round-off is ~3e-14): f = -s x0 + (x0 - w)^2 / 2 past the wall w = 1e-4, ten
// rattler coordinates free within +-1e-9 of their place and held by springs of stiffness 1
// beyond, and 49 stiff coordinates of curvature 1, with noise of up to 2e-15 in each gradient
// component. The slider's force is the only component above the round-off. The rattlers' modes
// are as flat as the slider's, so a step that follows the noise moves each rattler about as far
// as the slider: a slide longer than ~1e-9 drives them into their cages and is rejected.
TEST(TrustRegion, DoesNotChaseTheGradientRoundoffAlongZeroModes) {
  constexpr int n = 60, n_rattlers = 10;
  constexpr double s = 1.5e-14, w = 1e-4, cage = 1e-9, noise = 2e-15;
  const DenseObjective f = [&](const Eigen::VectorXd& v, DenseEvaluation& e) {
    const double x0 = v[0], past = std::max(0.0, x0 - w);
    e.value = 1e-13 - s * x0 + 0.5 * past * past;
    e.gradient.resize(n);
    e.hessian = Eigen::MatrixXd::Zero(n, n);
    e.gradient[0] = -s + past;
    e.hessian(0, 0) = x0 > w ? 1.0 : 0.0;
    for (int i = 1; i < n; ++i) {
      const bool rattler = i <= n_rattlers;
      const double out = rattler ? std::copysign(std::max(0.0, std::abs(v[i]) - cage), v[i]) : v[i];
      e.value += 0.5 * out * out;
      e.gradient[i] = out;
      e.hessian(i, i) = out != 0 || !rattler ? 1.0 : 0.0;
    }
    for (int i = 0; i < n; ++i) e.gradient[i] += noise * hashed_noise(x0, v[i], i);
    e.roundoff = 1e-20;
    e.gradient_roundoff = noise * std::sqrt(static_cast<double>(n));
  };
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  const TrustRegionResult r = trust_region_minimize(f, v, no_gauge(n));
  ASSERT_TRUE(r.converged) << r.message << " at x0 = " << v[0];
  EXPECT_NEAR(v[0], w + s, 1e-14);  // at the wall
  EXPECT_LT(r.iterations, 300);
  std::printf("[ measured ] slider far from its wall among rattlers: %d iterations\n", r.iterations);
}

// The trial point is the current point plus the step, rounded once. f = |P (x - x*)|^2 / 2 on
// n = 384 coordinates near 16 (an N = 128 box), P the projector off the two translations (the
// gauge), x* - x0 a step of norm 1e-4 orthogonal to them: the Newton step from x0 is x* - x0, and
// its reduced form must not be summed into x0 column by column. That rounds every partial sum at
// the size of the coordinates: the trial point was off x* by up to 7 ulps (N = 128, R = 1.5,
// seed 4, whose trust region could then not finish a slide at the gradient's round-off).
TEST(TrustRegion, TakesItsTrialPointAsTheCurrentPointPlusTheStepRoundedOnce) {
  constexpr int n = 384;
  Eigen::MatrixXd gauge = Eigen::MatrixXd::Zero(n, 2);
  for (int i = 0; i < n / 2; ++i) {
    gauge(2 * i, 0) = gauge(2 * i + 1, 1) = 1 / std::sqrt(n / 2.0);
  }
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n) - gauge * gauge.transpose();
  Eigen::VectorXd x0(n), d(n);
  for (int i = 0; i < n; ++i) {
    x0[i] = 16.0 + std::ldexp(static_cast<double>((i * 7919) % 1024), -10);  // in [16, 17)
    d[i] = hashed_noise(0.0, 1.0, i);
  }
  d = P * d;
  d *= 1e-4 / d.norm();
  const Eigen::VectorXd x_star = x0 + d;
  std::vector<Eigen::VectorXd> evaluated;
  const DenseObjective f = [&](const Eigen::VectorXd& v, DenseEvaluation& e) {
    evaluated.push_back(v);
    const Eigen::VectorXd r = P * (v - x_star);
    e.value = 0.5 * r.squaredNorm();
    e.gradient = r;
    e.hessian = P;
  };
  Eigen::VectorXd v = x0;
  trust_region_minimize(f, v, gauge);
  ASSERT_GE(evaluated.size(), 2u);
  const double ulp = std::ldexp(1.0, -48);  // of the coordinates in [16, 32)
  const double off = (evaluated[1] - x_star).cwiseAbs().maxCoeff();
  std::printf("[ measured ] first trial point off the minimum by %.2g ulp (max over %d coordinates)\n", off / ulp, n);
  EXPECT_LE(off, ulp);
}

// Above max_size it neither evaluates nor moves, and says why.
TEST(TrustRegion, RefusesAProblemAboveItsSizeLimit) {
  int calls = 0;
  const DenseObjective f = [&calls](const Eigen::VectorXd& v, DenseEvaluation& e) {
    ++calls;
    e.value = v.squaredNorm();
    e.gradient = 2 * v;
    e.hessian = 2 * Eigen::MatrixXd::Identity(v.size(), v.size());
  };
  Eigen::VectorXd v = Eigen::VectorXd::Constant(3, 0.5);
  TrustRegionOptions o;
  o.max_size = 2;
  const TrustRegionResult r = trust_region_minimize(f, v, no_gauge(3), o);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(v, Eigen::VectorXd::Constant(3, 0.5));
  EXPECT_NE(r.message.find("too many degrees of freedom"), std::string::npos) << r.message;
  o.max_size = 3;
  EXPECT_TRUE(trust_region_minimize(f, v, no_gauge(3), o).converged);
}

// f = (x0 - x1 - 1)^2 + x2^2 is flat along (1, 1, 0): with that direction as gauge the iterate
// never moves along it.
TEST(TrustRegion, DoesNotMoveAlongTheGaugeModes) {
  const DenseObjective f = [](const Eigen::VectorXd& v, DenseEvaluation& e) {
    const double d = v[0] - v[1] - 1;
    e.value = d * d + v[2] * v[2];
    e.gradient = Eigen::Vector3d(2 * d, -2 * d, 2 * v[2]);
    e.hessian = Eigen::Matrix3d{{2, -2, 0}, {-2, 2, 0}, {0, 0, 2}};
  };
  Eigen::MatrixXd gauge = Eigen::Vector3d(1, 1, 0) / std::sqrt(2.0);
  Eigen::VectorXd v = Eigen::Vector3d(0.3, 0.2, -0.4);
  const TrustRegionResult r = trust_region_minimize(f, v, gauge);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(v[0] + v[1], 0.5, 1e-15);
  EXPECT_NEAR(v[0] - v[1], 1.0, 1e-14);
  EXPECT_NEAR(v[2], 0.0, 1e-14);
}

// f = (x - 2)^2 is inadmissible (+inf) beyond x = 1: no step lands there, and the iterate stops at
// the wall without claiming convergence.
TEST(TrustRegion, NeverAcceptsAnInadmissiblePoint) {
  int beyond = 0;
  const DenseObjective f = [&](const Eigen::VectorXd& v, DenseEvaluation& e) {
    e.gradient = Eigen::VectorXd::Constant(1, 2 * (v[0] - 2));
    e.hessian = Eigen::MatrixXd::Constant(1, 1, 2.0);
    e.value = v[0] > 1 ? std::numeric_limits<double>::infinity() : (v[0] - 2) * (v[0] - 2);
    beyond += v[0] > 1;
  };
  Eigen::VectorXd v = Eigen::VectorXd::Zero(1);
  TrustRegionOptions o;
  o.initial_radius = 0.3;
  const TrustRegionResult r = trust_region_minimize(f, v, no_gauge(1), o);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.message.empty());
  EXPECT_LE(v[0], 1.0);
  EXPECT_GT(v[0], 0.99);
  EXPECT_GT(beyond, 0) << "the test is about steps that reach the inadmissible region";
}

TEST(TrustRegion, ReportsAnInadmissibleStart) {
  const DenseObjective f = [](const Eigen::VectorXd&, DenseEvaluation& e) {
    e.value = std::numeric_limits<double>::infinity();
  };
  Eigen::VectorXd v = Eigen::VectorXd::Zero(2);
  const TrustRegionResult r = trust_region_minimize(f, v, no_gauge(2));
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.message, "the start is inadmissible");
}

}  // namespace
}  // namespace phigamma
