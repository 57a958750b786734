// Tests of src/minimize/newton.cpp: round-off force balance from a FIRE-relaxed jammed packing, the
// pseudo-inverse on a known null space, non-convergence as a status, and saddle detection.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/QR>
#include <Eigen/SparseCore>

#include "minimize/fire.hpp"
#include "minimize/newton.hpp"
#include "minimize/packing_objective.hpp"
#include "model/affine.hpp"
#include "support/jammed_packings.hpp"

namespace phigamma {
namespace {

Eigen::MatrixXd random_orthogonal(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  Eigen::MatrixXd M(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) M(a, b) = g(rng);
  return Eigen::HouseholderQR<Eigen::MatrixXd>(M).householderQ();
}

/// U = (1/2) (q - c)^T A (q - c) as a Hessian objective.
HessianObjective quadratic(const Eigen::MatrixXd& A, const Eigen::VectorXd& c) {
  return [A, c](const Eigen::VectorXd& q) {
    SecondOrderEvaluation e;
    e.gradient = A * (q - c);
    e.energy = 0.5 * (q - c).dot(e.gradient);
    e.hessian = A.sparseView();
    return e;
  };
}

/// A jammed packing taken one compression step (Delta phi / phi = 2e-3) further and relaxed by FIRE
/// alone to the relax() hand-over point (1e-4 of the mean contact force): the state Newton gets.
Packing fire_relaxed(int N, double R, double P, std::uint64_t seed) {
  const CompressionResult& c = test::jammed(N, R, P, seed);
  EXPECT_TRUE(c.converged) << c.message;
  Packing p = c.packing;
  scale_to_phi(p, packing_fraction(p) * (1 + 2e-3));
  double mean_force = 0;
  const auto terms = test::active_terms_of(p);
  for (const Term& t : terms) mean_force += std::abs(t.dV);
  mean_force /= static_cast<double>(terms.size());
  NeighbourList nl;
  FireOptions fo;
  fo.force_tol = 1e-4 * mean_force;
  const FireResult fr = fire_minimize(gradient_objective(p, nl), p.q, inverse_masses(p), fo);
  EXPECT_TRUE(fr.converged);
  EXPECT_GT(fr.max_force, 1e-13);  // far from round-off: Newton has work to do
  return p;
}

/// Newton from the FIRE-relaxed state; checks round-off balance by a fresh evaluation.
void expect_newton_converges(double R, std::uint64_t seed) {
  SCOPED_TRACE("N = 16, R = " + std::to_string(R) + ", seed " + std::to_string(seed));
  Packing p = fire_relaxed(16, R, 1e-4, seed);
  const double before = test::max_residual(p);
  NeighbourList nl;
  const NewtonResult r = newton_minimize(hessian_objective(p, nl), p.q, NewtonOptions{});
  const double after = test::max_residual(p);  // fresh evaluation
  std::printf("[ measured ] Newton N=16 R=%.1f seed %d: residual %.2e -> %.2e (reported %.2e) in %d "
              "iterations%s%s\n",
              R, static_cast<int>(seed), before, after, r.max_force, r.iterations,
              r.converged ? "" : ", not converged: ", r.message.c_str());
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_TRUE(r.is_minimum);
  EXPECT_TRUE(r.message.empty());
  EXPECT_LT(r.max_force, 1e-13);
  EXPECT_LT(after, 1e-13);
  EXPECT_LE(r.iterations, 20);
  EXPECT_GT(r.iterations, 0);
}

TEST(Newton, ReachesRoundOffForceBalanceFromAFireRelaxedPacking) {
  for (std::uint64_t seed : {1u, 4u, 5u}) expect_newton_converges(1.0, seed);
  for (std::uint64_t seed : {1u, 2u, 3u}) expect_newton_converges(2.0, seed);
}

// FAILS with the current src/minimize/newton.cpp (see the report of the test session): the
// Levenberg-Marquardt step solves (H + mu I) dq = -g with mu = 1e-12 max|H_ii|, so any weight of g
// on an exact zero mode of H is amplified by 1/mu instead of being dropped. Disks, seeds 2 and 3:
// the round-off weight (~1e-20) of g on the rigid translation of the non-rattler network (a zero
// mode distinct from the global translation when a rattler has no contacts) becomes a rigid
// translation of ~3e-9 of the network into a rattler that touches it at a gap of ~0: a new contact
// appears, the gradient norm rises on every backtracking step and Newton reports "stagnated" at
// max|g| = 1.0e-12 / 3.4e-12. R = 2, seed 7: the FIRE state has a collective zero mode of H
// (extra_zero_modes = 1) on which g has weight 8e-14; the step slides along it by ~1e-2 and Newton
// stagnates at 1.1e-7. Newton with pseudo-inverse steps (pseudo_inverse_solve, threshold 1e-10) on
// the same states reaches max|g| < 2e-15 in two steps.
TEST(Newton, ConvergesWhenTheHessianHasZeroModesBeyondTheGlobalTranslations) {
  for (std::uint64_t seed : {2u, 3u}) expect_newton_converges(1.0, seed);
  expect_newton_converges(2.0, 7);
}

TEST(Newton, PseudoInverseSolveOnAKnownNullSpace) {
  // H = Q diag(0, 0, -3, 0.5, 2, 7) Q^T: two zero modes, one negative eigenvalue.
  const int n = 6;
  const Eigen::MatrixXd Q = random_orthogonal(n, 11);
  Eigen::VectorXd lam(n);
  lam << 0, 0, -3, 0.5, 2, 7;
  const Eigen::MatrixXd H = Q * lam.asDiagonal() * Q.transpose();
  Eigen::VectorXd y(n);
  y << 4, -5, 1, 2, 3, -1;  // components of b along Q, including the null space
  const Eigen::VectorXd b = Q * y;
  const PseudoInverseSolve s = pseudo_inverse_solve(H, b, 1e-10);
  EXPECT_EQ(s.zero_modes, 2);
  EXPECT_NEAR(s.min_eigenvalue, -3.0, 1e-12);
  Eigen::VectorXd expected_y(n);
  expected_y << 0, 0, 1 / -3.0, 2 / 0.5, 3 / 2.0, -1 / 7.0;
  const Eigen::VectorXd x_expected = Q * expected_y;
  EXPECT_LT((s.x - x_expected).cwiseAbs().maxCoeff(), 1e-12);
  // No weight on the null space; H x is b projected on the range.
  EXPECT_LT(std::abs(Q.col(0).dot(s.x)) + std::abs(Q.col(1).dot(s.x)), 1e-12);
  const Eigen::VectorXd b_range = b - Q.col(0) * y[0] - Q.col(1) * y[1];
  EXPECT_LT((H * s.x - b_range).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Newton, ZeroIterationsFromAnUnconvergedStateIsNotConverged) {
  Packing p = fire_relaxed(16, 2.0, 1e-4, 1);
  const Eigen::VectorXd q0 = p.q;
  NeighbourList nl;
  NewtonOptions opt;
  opt.max_iterations = 0;
  const NewtonResult r = newton_minimize(hessian_objective(p, nl), p.q, opt);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_FALSE(r.message.empty());
  EXPECT_GT(r.max_force, opt.force_tol);
  EXPECT_EQ(p.q, q0);  // nothing moved
}

TEST(Newton, QuadraticMinimumInOneStep) {
  const int n = 5;
  const Eigen::MatrixXd Q = random_orthogonal(n, 3);
  Eigen::VectorXd lam(n);
  lam << 0.3, 1, 2, 4, 9;
  const Eigen::MatrixXd A = Q * lam.asDiagonal() * Q.transpose();
  const Eigen::VectorXd c = Eigen::VectorXd::LinSpaced(n, -1, 1);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  const NewtonResult r = newton_minimize(quadratic(A, c), q, NewtonOptions{});
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_TRUE(r.is_minimum);
  EXPECT_LE(r.iterations, 2);
  EXPECT_LT((q - c).cwiseAbs().maxCoeff(), 1e-13);
}

// U = (q - c)^2 / 2 whose gradient carries a "round-off" of +-5e-14 (its sign that of q - c), so
// that |grad U| >= 5e-14 everywhere: Newton cannot get below it. It counts as converged where that is below the floor eps |q| max |H_ii| of the
// coordinates (|q| ~ 1e3: 2.2e-13), and not where the coordinates are ~1 (floor 2.2e-16).
TEST(Newton, ConvergesAtTheRoundOffFloorOfTheCoordinates) {
  for (const double c : {1000.1, 1.1}) {
    SCOPED_TRACE("c = " + std::to_string(c));
    const HessianObjective f = [c](const Eigen::VectorXd& q) {
      SecondOrderEvaluation e;
      e.energy = 0.5 * (q[0] - c) * (q[0] - c);
      e.gradient = Eigen::VectorXd::Constant(1, (q[0] - c) + (q[0] >= c ? 5e-14 : -5e-14));
      e.hessian.resize(1, 1);
      e.hessian.insert(0, 0) = 1.0;
      return e;
    };
    Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.3);
    const NewtonResult r = newton_minimize(f, q, NewtonOptions{});
    EXPECT_NEAR(q[0], c, 1e-12);
    EXPECT_EQ(r.converged, c > 100) << r.message << " (max |g| " << r.max_force << ")";
  }
}

TEST(Newton, SaddleIsReportedAsNotAMinimum) {
  // Eigenvalues (1, -1, 2) in a rotated basis: Newton jumps onto the saddle point c, where the
  // gradient vanishes; the result must say it is not a minimum.
  const int n = 3;
  const Eigen::MatrixXd Q = random_orthogonal(n, 7);
  Eigen::VectorXd lam(n);
  lam << 1, -1, 2;
  const Eigen::MatrixXd A = Q * lam.asDiagonal() * Q.transpose();
  const Eigen::VectorXd c(Eigen::Vector3d(0.2, -0.1, 0.4));
  Eigen::VectorXd q = c + 1e-3 * Eigen::VectorXd::Ones(n);
  const NewtonResult r = newton_minimize(quadratic(A, c), q, NewtonOptions{});
  EXPECT_LT(r.max_force, 1e-13);
  EXPECT_FALSE(r.is_minimum);
  // Starting exactly on the saddle: zero iterations, still not a minimum.
  Eigen::VectorXd q2 = c;
  const NewtonResult r2 = newton_minimize(quadratic(A, c), q2, NewtonOptions{});
  EXPECT_EQ(r2.iterations, 0);
  EXPECT_FALSE(r2.is_minimum);
}

}  // namespace
TEST(Newton, GivesUpAfterSlowIterationsWhereThereIsNoStationaryPoint) {
  // The ghost of a saddle-node: U = x^3/3 + eps x has U' = x^2 + eps > 0 everywhere. Newton
  // halves x while x >> sqrt(eps), then gains less than a factor 2 per iteration near the ghost.
  const double eps = 1e-6;
  const HessianObjective ghost = [&](const Eigen::VectorXd& q) {
    SecondOrderEvaluation e;
    const double x = q[0];
    e.energy = x * x * x / 3 + eps * x;
    e.gradient = Eigen::VectorXd::Constant(1, x * x + eps);
    e.hessian.resize(1, 1);
    e.hessian.insert(0, 0) = 2 * x;
    return e;
  };
  NewtonOptions patient, limited;
  limited.max_slow_iterations = 3;
  Eigen::VectorXd q1 = Eigen::VectorXd::Constant(1, 1.0), q2 = q1;
  const NewtonResult crawl = newton_minimize(ghost, q1, patient);
  const NewtonResult quit = newton_minimize(ghost, q2, limited);
  EXPECT_FALSE(crawl.converged);
  EXPECT_FALSE(quit.converged);
  EXPECT_NE(quit.message.find("no quadratic convergence"), std::string::npos) << quit.message;
  EXPECT_LT(quit.iterations, crawl.iterations);
  // Where Newton converges it is unaffected: a quadratic minimum still takes one step.
  const int n = 4;
  const Eigen::MatrixXd Q = random_orthogonal(n, 5);
  Eigen::VectorXd lam(n);
  lam << 0.5, 1, 3, 8;
  const Eigen::VectorXd c = Eigen::VectorXd::LinSpaced(n, -1, 1);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  const NewtonResult r = newton_minimize(quadratic(Q * lam.asDiagonal() * Q.transpose(), c), q, limited);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.iterations, 2);
}

}  // namespace phigamma
