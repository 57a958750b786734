// Linear response by a pseudo-inverse of H on the non-rattler space (dense, or sparse at large N).
#include "mechanics/linear_response.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "mechanics/gauged_sparse.hpp"
#include "model/energy.hpp"

namespace phigamma {
namespace {

void sparse_response(const Packing& p, const std::vector<Term>& terms, const FloppyParticles& floppy,
                     const std::vector<int>& dofs, const AffineDerivatives& ad, LinearResponse& lr) {
  const int n = static_cast<int>(dofs.size());
  const GaugedSparseMatrix H(restrict_to(hessian_sparse(terms, p.n_dof()), dofs), gauge_modes(p, dofs, floppy));
  Eigen::MatrixXd Xi(n, 2);
  for (int a = 0; a < n; ++a) {
    Xi(a, 0) = ad.Xi[0][dofs[a]];
    Xi(a, 1) = ad.Xi[1][dofs[a]];
  }
  const Eigen::MatrixXd V = H.solve(Xi);  // H^+ Xi
  lr.min_eigenvalue = H.min_eigenvalue();
  const Eigen::MatrixXd& Z = H.zero_modes();
  lr.dropped_modes = static_cast<int>(Z.cols()) - 2;
  if (lr.dropped_modes > 0) lr.xi_on_dropped = (Z.rightCols(lr.dropped_modes).transpose() * Xi).cwiseAbs().maxCoeff();
  lr.d2U_relaxed = ad.d2U - Xi.transpose() * V;
  for (int mu = 0; mu < 2; ++mu)
    for (int a = 0; a < n; ++a) lr.nonaffine_velocity[mu][dofs[a]] = -V(a, mu);
}

}  // namespace

LinearResponse linear_response(const Packing& p, const std::vector<Term>& all_terms,
                               const FloppyParticles& floppy, const LinearResponseOptions& opt) {
  const std::vector<Term> terms = backbone_terms(all_terms, floppy);
  LinearResponse lr;
  lr.area = p.box.area();
  lr.phi = packing_fraction(p);
  const AffineDerivatives ad = affine_derivatives(terms, p.n_dof());
  lr.dU = ad.dU;
  lr.d2U_affine = ad.d2U;
  const std::vector<int> dofs = non_rattler_dofs(p, floppy);
  const int n = static_cast<int>(dofs.size());
  lr.nonaffine_velocity = {Eigen::VectorXd::Zero(p.n_dof()), Eigen::VectorXd::Zero(p.n_dof())};
  lr.d2U_relaxed = ad.d2U;
  if (n == 0) return lr;
  if (use_sparse(opt.linear_algebra, n, floppy.extra_zero_modes)) {
    sparse_response(p, terms, floppy, dofs, ad, lr);
    return lr;
  }

  const Eigen::MatrixXd Hfull = hessian_dense(terms, p.n_dof());
  Eigen::MatrixXd H(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) H(a, b) = Hfull(dofs[a], dofs[b]);
  // Projector onto the complement of the two translations of the non-rattlers.
  const Eigen::MatrixXd T = translation_modes(p, dofs);
  const Eigen::MatrixXd Pi = Eigen::MatrixXd::Identity(n, n) - T * T.transpose();
  const Eigen::MatrixXd PHP = Pi * H * Pi;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (PHP + PHP.transpose()));
  const Eigen::VectorXd& lam = es.eigenvalues();
  const double tau = opt.threshold * std::max(lam.cwiseAbs().maxCoeff(), 1e-300);

  Eigen::MatrixXd Xi(n, 2);
  for (int a = 0; a < n; ++a) {
    Xi(a, 0) = ad.Xi[0][dofs[a]];
    Xi(a, 1) = ad.Xi[1][dofs[a]];
  }
  const Eigen::MatrixXd C = es.eigenvectors().transpose() * Xi;  // n x 2
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(n, 2);
  lr.min_eigenvalue = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    if (lam[k] <= tau) {
      ++lr.dropped_modes;
      lr.xi_on_dropped = std::max(lr.xi_on_dropped, C.row(k).cwiseAbs().maxCoeff());
      if (lam[k] < -tau) lr.min_eigenvalue = std::min(lr.min_eigenvalue, lam[k]);
      continue;
    }
    lr.min_eigenvalue = std::min(lr.min_eigenvalue, lam[k]);
    Y.row(k) = C.row(k) / lam[k];
  }
  lr.dropped_modes -= 2;  // the translations are always dropped
  const Eigen::MatrixXd V = es.eigenvectors() * Y;  // H^+ Xi
  lr.d2U_relaxed = ad.d2U - Xi.transpose() * V;
  for (int mu = 0; mu < 2; ++mu)
    for (int a = 0; a < n; ++a) lr.nonaffine_velocity[mu][dofs[a]] = -V(a, mu);
  return lr;
}

}  // namespace phigamma
