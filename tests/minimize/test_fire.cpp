// Tests of src/minimize/fire.cpp: convergence on a stiff anisotropic quadratic, the iteration cap and
// observer as statuses, the per-thread work account, and the energy criterion on an unjammed disk
// state.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include <Eigen/QR>

#include "minimize/fire.hpp"
#include "minimize/packing_objective.hpp"
#include "support/random_states.hpp"

namespace phigamma {
namespace {

/// U = (1/2) (q - c)^T A (q - c) with A = Q diag(k) Q^T, k log-spaced over two decades: a condition
/// number of 100 with principal axes that are not the coordinate axes.
struct Quadratic {
  Eigen::MatrixXd A;
  Eigen::VectorXd c;
  double k_min = 0.1, k_max = 10.0;
  explicit Quadratic(int n) {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g;
    Eigen::MatrixXd M(n, n);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) M(a, b) = g(rng);
    const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(M).householderQ();
    Eigen::VectorXd k(n);
    for (int a = 0; a < n; ++a) k[a] = k_min * std::pow(k_max / k_min, a / double(n - 1));
    A = Q * k.asDiagonal() * Q.transpose();
    A = 0.5 * (A + A.transpose());
    c.resize(n);
    for (int a = 0; a < n; ++a) c[a] = g(rng);
  }
  GradientObjective objective() const {
    return [this](const Eigen::VectorXd& q, Eigen::VectorXd& grad) {
      grad = A * (q - c);
      return 0.5 * (q - c).dot(grad);
    };
  }
};

TEST(Fire, MinimisesAnAnisotropicQuadraticToTheForceTolerance) {
  const int n = 12;
  const Quadratic f(n);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  FireOptions opt;
  opt.force_tol = 1e-12;
  const FireResult r = fire_minimize(f.objective(), q, Eigen::VectorXd::Ones(n), opt);
  ASSERT_TRUE(r.converged);
  EXPECT_GT(r.iterations, 0);
  EXPECT_LT(r.iterations, 100000);
  EXPECT_LT(r.max_force, opt.force_tol);
  // The reported residual is that of the returned q.
  const Eigen::VectorXd g = f.A * (q - f.c);
  EXPECT_DOUBLE_EQ(r.max_force, g.cwiseAbs().maxCoeff());
  EXPECT_NEAR(r.energy, 0.5 * (q - f.c).dot(g), 1e-30);
  // |q - c| <= |grad| / k_min.
  EXPECT_LT((q - f.c).norm(), std::sqrt(double(n)) * opt.force_tol / f.k_min);
  EXPECT_LT(r.energy, 1e-20);
}

TEST(Fire, IterationCapIsReportedAsNotConverged) {
  const int n = 12;
  const Quadratic f(n);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  FireOptions opt;
  opt.max_iterations = 10;
  const FireResult r = fire_minimize(f.objective(), q, Eigen::VectorXd::Ones(n), opt);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 10);
  EXPECT_GT(r.max_force, opt.force_tol);
  // It did move downhill from U(0) = c^T A c / 2.
  EXPECT_LT(r.energy, 0.5 * f.c.dot(f.A * f.c));
}

TEST(Fire, ObserverCanStopTheRun) {
  const int n = 12;
  const Quadratic f(n);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  int calls = 0;
  const FireResult r = fire_minimize(f.objective(), q, Eigen::VectorXd::Ones(n), FireOptions{},
                                     [&](long, double, double) { return ++calls < 1; });
  EXPECT_EQ(calls, 1);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(q, Eigen::VectorXd::Zero(n));
}

TEST(Fire, WorkOfTheCallingThreadIsCountedCallByCall) {
  const int n = 12;
  const Quadratic f(n);
  const FireWork w0 = fire_work();
  long iterations = 0;
  for (long cap : {10L, 25L}) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
    FireOptions opt;
    opt.max_iterations = cap;
    iterations += fire_minimize(f.objective(), q, Eigen::VectorXd::Ones(n), opt).iterations;
  }
  const FireWork w1 = fire_work();
  EXPECT_EQ(w1.calls - w0.calls, 2);
  EXPECT_EQ(w1.iterations - w0.iterations, iterations);
  EXPECT_EQ(iterations, 35);
  EXPECT_GT(w1.seconds, w0.seconds);
  // Another thread has its own account, untouched by this one's calls.
  FireWork other{-1, -1, -1};
  std::thread([&] { other = fire_work(); }).join();
  EXPECT_EQ(other.calls, 0);
  EXPECT_EQ(other.iterations, 0);
  EXPECT_EQ(other.seconds, 0.0);
}

TEST(Fire, UnjammedDiskStateRelaxesByTheEnergyCriterion) {
  // Random overlapping disks at phi = 0.5, far below jamming: the overlaps can all be removed.
  for (int N : {16, 64}) {
    for (unsigned seed : {1u, 2u, 3u}) {
      SCOPED_TRACE("N = " + std::to_string(N) + ", seed " + std::to_string(seed));
      Packing p = test::random_state(N, 1.0, 0.5, 0.0, seed);
      ASSERT_GT(test::fresh_energy(p), 1e-3);  // it does start with overlaps
      NeighbourList nl;
      FireOptions opt;
      opt.energy_tol = N * 1e-20;
      const FireResult r = fire_minimize(gradient_objective(p, nl), p.q, inverse_masses(p), opt);
      ASSERT_TRUE(r.converged);
      EXPECT_LT(r.energy / N, 1e-20);
      EXPECT_LT(r.energy, opt.energy_tol);  // the energy criterion was met (overlaps may even be 0)
      EXPECT_LT(test::fresh_energy(p) / N, 1e-20);
    }
  }
}

}  // namespace
}  // namespace phigamma
