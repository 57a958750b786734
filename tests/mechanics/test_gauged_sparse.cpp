// Tests of src/mechanics/gauged_sparse.cpp (N = 16, R = 1.5, P = 1e-7, seed 3 has a slider): on the Hessians of jammed packings (with sliders where
// they occur) the sparse, pinned solves, inertia and eigenvalues equal the dense pseudo-inverse and
// eigendecomposition on the complement of the translations and sliders, also for a matrix made
// unstable and for the bordered enthalpy matrix of pressure paths.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "mechanics/gauged_sparse.hpp"
#include "util/sparse_eigen.hpp"
#include "model/affine.hpp"
#include "support/jammed_packings.hpp"

namespace phigamma {
namespace {

struct Dense {
  Eigen::VectorXd lam;  // eigenvalues on the complement of Z, ascending
  Eigen::MatrixXd V;
};
/// Eigenpairs of K on the complement of span(Z), from an orthonormal basis Q of that complement.
Dense dense_complement(const Eigen::MatrixXd& K, const Eigen::MatrixXd& Z) {
  const int n = static_cast<int>(K.rows()), k = static_cast<int>(Z.cols());
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Z);
  const Eigen::MatrixXd Q = (qr.householderQ() * Eigen::MatrixXd::Identity(n, n)).rightCols(n - k);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Q.transpose() * K * Q);
  return {es.eigenvalues(), Q * es.eigenvectors()};
}

Eigen::MatrixXd dense_solve(const Dense& d, const Eigen::MatrixXd& b) {
  return d.V * ((d.V.transpose() * b).array().colwise() / d.lam.array()).matrix();
}

struct Problem {
  Packing p;
  FloppyParticles floppy;
  std::vector<int> dofs;
  Eigen::SparseMatrix<double> H;
  GaugeModes z;
  Eigen::VectorXd xi_lambda;  // on the free dofs, orthogonal to the zero modes
  double k = 0;                // U_lambda lambda + 4 P A
};

Problem problem(int N, double R, double P, int seed) {
  const CompressionResult& c = test::jammed(N, R, P, seed);
  EXPECT_TRUE(c.converged) << c.message;
  Problem pr;
  pr.p = c.packing;
  const std::vector<Term> all = test::active_terms_of(pr.p);
  pr.floppy = find_floppy_particles(pr.p, all);
  const std::vector<Term> terms = backbone_terms(all, pr.floppy);
  pr.dofs = non_rattler_dofs(pr.p, pr.floppy);
  pr.H = restrict_to(hessian_sparse(terms, pr.p.n_dof()), pr.dofs);
  pr.z = gauge_modes(pr.p, pr.dofs, pr.floppy);
  const AffineDerivatives ad = affine_derivatives(terms, pr.p.n_dof());
  pr.xi_lambda.resize(pr.dofs.size());
  for (size_t a = 0; a < pr.dofs.size(); ++a) pr.xi_lambda[a] = ad.Xi[1][pr.dofs[a]];
  pr.xi_lambda -= pr.z.basis * (pr.z.basis.transpose() * pr.xi_lambda);
  pr.k = ad.d2U(1, 1) + 4.0 * P * pr.p.box.area();
  return pr;
}

Eigen::MatrixXd rhs(int n, int cols) {
  Eigen::MatrixXd b(n, cols);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < cols; ++c) b(i, c) = std::cos(0.37 * i + 1.3 * c) + 0.2 * c;
  return b;
}

using Case = test::PackingCase;

class GaugedSparseCase : public ::testing::TestWithParam<Case> {};

TEST_P(GaugedSparseCase, ZeroModesAreExactNullVectors) {
  const Case c = GetParam();
  const Problem pr = problem(c.N, c.R, c.P, c.seed);
  const Eigen::MatrixXd H(pr.H);
  EXPECT_EQ(pr.z.basis.cols(), 2 + pr.floppy.n_sliders);
  EXPECT_LT((pr.z.basis.transpose() * pr.z.basis - Eigen::MatrixXd::Identity(pr.z.basis.cols(), pr.z.basis.cols()))
                .cwiseAbs()
                .maxCoeff(),
            1e-14);
  // The bare axial vectors are zero modes to the accuracy of the slider test; the refined ones
  // are exact eigenvectors, and span the same modes.
  const GaugedSparseMatrix g(pr.H, pr.z);
  ASSERT_TRUE(g.ok());
  const Eigen::MatrixXd& Z = g.zero_modes();
  ASSERT_EQ(Z.cols(), pr.z.basis.cols());
  EXPECT_LT((H * Z).cwiseAbs().maxCoeff(), 1e-12 * H.cwiseAbs().maxCoeff());
  EXPECT_LT((H * pr.z.basis).cwiseAbs().maxCoeff(), 1e-6 * H.cwiseAbs().maxCoeff());
  const Eigen::MatrixXd overlap = Z.transpose() * pr.z.basis;
  EXPECT_NEAR(overlap.squaredNorm(), static_cast<double>(Z.cols()), 1e-8);
}

TEST_P(GaugedSparseCase, SolveAndSmallestEigenvalueEqualDense) {
  const Case c = GetParam();
  const Problem pr = problem(c.N, c.R, c.P, c.seed);
  const Eigen::MatrixXd H(pr.H);
  const GaugedSparseMatrix g(pr.H, pr.z);
  ASSERT_TRUE(g.ok());
  const Eigen::MatrixXd& Z = g.zero_modes();
  const Dense d = dense_complement(H, Z);
  ASSERT_GT(d.lam[0], 0) << "the packing is stable";
  const int n = static_cast<int>(pr.dofs.size());
  const Eigen::MatrixXd b = rhs(n, 2);
  const Eigen::MatrixXd Pb = b - Z * (Z.transpose() * b);
  const Eigen::MatrixXd x = g.solve(b), x_ref = dense_solve(d, Pb);
  EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), 1e-8 * x_ref.cwiseAbs().maxCoeff());
  EXPECT_LT((Z.transpose() * x).cwiseAbs().maxCoeff(), 1e-10 * x.cwiseAbs().maxCoeff());
  EXPECT_EQ(g.negative_eigenvalues(), 0);
  // The dense eigenvalues carry an absolute round-off ~1e-15 lambda_max.
  const double lmax = d.lam.cwiseAbs().maxCoeff();
  EXPECT_NEAR(g.min_eigenvalue(), d.lam[0], std::max(1e-9 * d.lam[0], 1e-14 * lmax));
  EXPECT_NEAR(largest_eigenvalue_magnitude(pr.H), d.lam.cwiseAbs().maxCoeff(), 0.05 * d.lam.cwiseAbs().maxCoeff());
}

TEST_P(GaugedSparseCase, UnstableMatrixHasOneNegativeEigenvalue) {
  const Case c = GetParam();
  const Problem pr = problem(c.N, c.R, c.P, c.seed);
  // Soften the matrix along e (the x of two non-slider particles moving apart, orthogonal to the
  // zero modes, which so stay exact) until one eigenvalue is negative.
  const int n = static_cast<int>(pr.dofs.size());
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
  e[pr.z.pinned_x] = 1.0;
  for (int a = n - 1; a >= 0; --a) {
    const bool axial = std::any_of(pr.z.axial.begin(), pr.z.axial.end(), [&](auto& m) { return m.x == a; });
    if (a != pr.z.pinned_x && pr.dofs[a] % pr.p.dof_per_particle() == 0 && !axial) {
      e[a] = -1.0;
      break;
    }
  }
  // The refined slider modes reach beyond the slider: project them out so that they stay exact.
  const GaugedSparseMatrix g0(pr.H, pr.z);
  e -= g0.zero_modes() * (g0.zero_modes().transpose() * e);
  e /= e.norm();
  const Eigen::MatrixXd H0(pr.H);
  // H - alpha e e^T is singular on the complement at alpha = 1 / (e . H^+ e): just past it one
  // eigenvalue is slightly negative, as next to a fold.
  const double alpha = 1.01 / e.dot(g0.solve(e).col(0));
  Eigen::SparseMatrix<double> Hu = pr.H - (alpha * e * e.transpose()).sparseView();
  const Eigen::MatrixXd Hd(Hu);
  const GaugedSparseMatrix g(Hu, pr.z);
  ASSERT_TRUE(g.ok());
  const Eigen::MatrixXd& Z = g.zero_modes();
  const Dense d = dense_complement(Hd, Z);
  ASSERT_LT(d.lam[0], 0);
  ASSERT_GT(d.lam[1], 0);
  EXPECT_EQ(g.negative_eigenvalues(), 1);
  const double lmax = d.lam.cwiseAbs().maxCoeff();
  EXPECT_NEAR(g.min_eigenvalue(), d.lam[0], std::max(1e-9 * std::abs(d.lam[0]), 1e-14 * lmax));
  const Eigen::MatrixXd b = rhs(n, 1);
  const Eigen::MatrixXd x = g.solve(b), x_ref = dense_solve(d, b - Z * (Z.transpose() * b));
  // Both solves carry round-off ~cond eps (cond = lambda_max / |lambda_min|).
  EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(),
            std::max(1e-8, 1e-15 * lmax / std::abs(d.lam[0])) * x_ref.cwiseAbs().maxCoeff());
  // Without zero modes known, the full matrix shows the same negative direction.
  const NegativeCurvature nc = negative_curvature(Hu, 1e-12 * H0.cwiseAbs().maxCoeff());
  EXPECT_EQ(nc.negative, 1);
  // The value carries the round-off of an operator whose zero modes sit at 1 / shift.
  EXPECT_NEAR(nc.value, d.lam[0], 1e-4 * std::abs(d.lam[0]));
  EXPECT_NEAR(std::abs(nc.vector.dot(d.V.col(0))), 1.0, 1e-8);
}

TEST_P(GaugedSparseCase, BorderedEnthalpyMatrixEqualsDense) {
  const Case c = GetParam();
  const Problem pr = problem(c.N, c.R, c.P, c.seed);
  const int n = static_cast<int>(pr.dofs.size());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + 1, n + 1);
  K.topLeftCorner(n, n) = Eigen::MatrixXd(pr.H);
  K.topRightCorner(n, 1) = pr.xi_lambda;
  K.bottomLeftCorner(1, n) = pr.xi_lambda.transpose();
  K(n, n) = pr.k;
  const GaugedSparseMatrix g(pr.H, pr.z, pr.xi_lambda, pr.k);
  ASSERT_TRUE(g.ok());
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(n + 1, pr.z.basis.cols());
  Z.topRows(n) = g.zero_modes();
  K.topRightCorner(n, 1) -= g.zero_modes() * (g.zero_modes().transpose() * pr.xi_lambda);
  K.bottomLeftCorner(1, n) = K.topRightCorner(n, 1).transpose();
  const Dense d = dense_complement(K, Z);
  EXPECT_EQ(g.negative_eigenvalues(), (d.lam.array() < 0).count());
  if (d.lam[0] > 0)
    EXPECT_NEAR(g.min_eigenvalue(), d.lam[0], std::max(1e-9 * d.lam[0], 1e-14 * d.lam.cwiseAbs().maxCoeff()));
  const Eigen::MatrixXd b = rhs(n + 1, 2);
  const Eigen::MatrixXd x = g.solve(b), x_ref = dense_solve(d, b - Z * (Z.transpose() * b));
  // Both solves carry round-off ~cond eps, as in the unbordered solve above (N = 16, R = 1.5,
  // P = 1e-7, seed 3: lambda = 3.2e-8 ... 109, and the two differ by 2e-8 relative).
  const double cond = d.lam.cwiseAbs().maxCoeff() / d.lam.cwiseAbs().minCoeff();
  EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), std::max(1e-8, 1e-15 * cond) * x_ref.cwiseAbs().maxCoeff());
}

TEST_P(GaugedSparseCase, NullSpaceOfAHessianWithRattlersHoldsTheirMotions) {
  const Case c = GetParam();
  const CompressionResult& cr = test::jammed(c.N, c.R, c.P, c.seed);
  ASSERT_TRUE(cr.converged);
  // All particles' dofs, rattlers included: free rattler dofs and sliders' axial motions are zero
  // modes beyond the translations (a count-rule rattler with one contact is not free along it).
  // Compare with the dense null space.
  const std::vector<Term> all = test::active_terms_of(cr.packing);
  FloppyParticles none;
  none.rattler.assign(cr.packing.N(), 0);
  none.slider.assign(cr.packing.N(), 0);
  std::vector<int> dofs(cr.packing.n_dof());
  for (int a = 0; a < cr.packing.n_dof(); ++a) dofs[a] = a;
  // Pin a particle that is not a rattler.
  const FloppyParticles f = find_floppy_particles(cr.packing, all);
  GaugeModes z = gauge_modes(cr.packing, dofs, none);
  for (int i = 0; i < cr.packing.N(); ++i)
    if (!f.rattler[i]) {
      z.pinned_x = cr.packing.dof_x(i);
      z.pinned_y = cr.packing.dof_y(i);
      break;
    }
  const Eigen::SparseMatrix<double> H = hessian_sparse(all, cr.packing.n_dof());
  const Eigen::MatrixXd Hd(H);
  const double lmax = largest_eigenvalue_magnitude(H);
  const Eigen::MatrixXd Zs = null_space_beyond_translations(H, z, 1e-12 * lmax);
  const Dense d = dense_complement(Hd, z.basis.leftCols(2));
  const int n_zero = static_cast<int>((d.lam.array().abs() <= 1e-12 * lmax).count());
  EXPECT_EQ(Zs.cols(), n_zero);
  if (Zs.cols() == 0) return;
  EXPECT_LT((Hd * Zs).cwiseAbs().maxCoeff(), 1e-10 * lmax);
  EXPECT_LT((z.basis.leftCols(2).transpose() * Zs).cwiseAbs().maxCoeff(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Packings, GaugedSparseCase,
                         ::testing::Values(Case{16, 1.5, 1e-7, 3}, Case{16, 1.0, 1e-4, 1}, Case{16, 1.5, 1e-4, 2},
                                           Case{16, 2.0, 1e-6, 3}, Case{32, 1.0, 1e-4, 2}, Case{64, 1.0, 1e-3, 1}),
                         [](const auto& info) { return test::case_label(info.param); });

}  // namespace
}  // namespace phigamma
