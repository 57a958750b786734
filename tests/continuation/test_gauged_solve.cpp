// Tests of gauged_solve (src/continuation/frozen_network.cpp): the LDLT solve in the complement of
// given gauge modes, which the Newton corrector uses once its steps are small, equals the
// eigendecomposition solve; gauged_min_eigenvalue equals its smallest kept eigenvalue.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Dense>

#include "continuation/frozen_network.hpp"

namespace phigamma {
namespace {

TEST(GaugedSolve, WithGivenGaugeModesEqualsTheEigendecompositionSolve) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int n : {5, 13, 31}) {
    for (int n_zero : {1, 2, 3}) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", n_zero = " + std::to_string(n_zero));
      Eigen::MatrixXd A(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) A(i, j) = g(rng);
      const Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
      const Eigen::MatrixXd Q = qr.householderQ();
      // Symmetric, indefinite (one negative eigenvalue, as past a fold), with an n_zero null space.
      Eigen::VectorXd lam(n);
      for (int k = 0; k < n; ++k) lam[k] = k < n_zero ? 0.0 : (k == n_zero ? -0.3 : 0.5 + k);
      const Eigen::MatrixXd M = Q * lam.asDiagonal() * Q.transpose();
      Eigen::MatrixXd b(n, 2);
      for (int i = 0; i < n; ++i) b(i, 0) = g(rng), b(i, 1) = g(rng);
      const GaugedSolve ref = gauged_solve(M, b, n_zero);
      ASSERT_EQ(ref.zero_modes.cols(), n_zero);
      EXPECT_NEAR(ref.min_eigenvalue, -0.3, 1e-12);
      const Eigen::MatrixXd x = gauged_solve(M, b, ref.zero_modes);
      EXPECT_LT((x - ref.x).cwiseAbs().maxCoeff(), 1e-10 * ref.x.cwiseAbs().maxCoeff());
      // The solution solves M x = b in the complement of the null space and has no null part.
      const Eigen::MatrixXd Z = Q.leftCols(n_zero);
      const Eigen::MatrixXd Pb = b - Z * (Z.transpose() * b);
      EXPECT_LT((M * x - Pb).cwiseAbs().maxCoeff(), 1e-10 * b.cwiseAbs().maxCoeff());
      EXPECT_LT((Z.transpose() * x).cwiseAbs().maxCoeff(), 1e-10 * x.cwiseAbs().maxCoeff());
      // The eigenvalues-only form (FrozenNetwork::stability) gives the same number, bit for bit.
      EXPECT_EQ(gauged_min_eigenvalue(M, n_zero), ref.min_eigenvalue);
    }
  }
}

}  // namespace
}  // namespace phigamma
