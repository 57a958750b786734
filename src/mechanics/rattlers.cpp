// Rattler and slider detection: contact-count rule plus Hessian null space.
#include "mechanics/rattlers.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "mechanics/gauged_sparse.hpp"
#include "model/contact_network.hpp"
#include "model/energy.hpp"
#include "util/sparse_eigen.hpp"

namespace phigamma {

std::vector<int> contacts_per_particle(const Packing& p, const std::vector<Term>& active,
                                       const std::vector<char>& excluded) {
  std::vector<int> count(p.N(), 0);
  for (const Contact& c : contacts_of(network_of(active), p.shape)) {
    if (excluded[c.i] || excluded[c.j]) continue;
    ++count[c.i];
    if (c.j != c.i) ++count[c.j];
  }
  return count;
}

std::vector<Term> backbone_terms(const std::vector<Term>& terms, const FloppyParticles& f) {
  std::vector<Term> out;
  out.reserve(terms.size());
  for (const Term& t : terms) {
    if (!f.rattler[t.key.A] && !f.rattler[t.key.B]) out.push_back(t);
  }
  return out;
}

std::vector<int> non_rattler_dofs(const Packing& p, const FloppyParticles& f) {
  std::vector<int> dofs;
  for (int i = 0; i < p.N(); ++i) {
    if (f.rattler[i]) continue;
    dofs.push_back(p.dof_x(i));
    dofs.push_back(p.dof_y(i));
    if (p.dof_theta(i) >= 0) dofs.push_back(p.dof_theta(i));
  }
  return dofs;
}

namespace {

void apply_count_rule(const Packing& p, const std::vector<Term>& active, FloppyParticles& f) {
  const int need = p.shape == Shape::disk ? 3 : 2;
  for (bool changed = true; changed;) {
    changed = false;
    const std::vector<int> count = contacts_per_particle(p, active, f.rattler);
    for (int i = 0; i < p.N(); ++i) {
      if (!f.rattler[i] && count[i] < need) {
        f.rattler[i] = 1;
        changed = true;
      }
    }
  }
}

/// Zero modes beyond the translations T of H on `dofs`: eigenvectors of H + lambda_max T T^T with
/// |eigenvalue| <= threshold lambda_max.
Eigen::MatrixXd dense_zero_modes(const std::vector<Term>& active, int n_dof, const std::vector<int>& dofs,
                                 const Eigen::MatrixXd& T, double threshold) {
  const int n = static_cast<int>(dofs.size());
  const Eigen::MatrixXd Hfull = hessian_dense(active, n_dof);
  Eigen::MatrixXd H(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) H(a, b) = Hfull(dofs[a], dofs[b]);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es0(H);
  const double lmax = std::max(es0.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
  H += lmax * T * T.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
  const double tau = threshold * lmax;
  std::vector<int> zero;
  for (int k = 0; k < n; ++k) {
    if (std::abs(es.eigenvalues()[k]) <= tau) zero.push_back(k);
  }
  Eigen::MatrixXd Z(n, zero.size());
  for (size_t k = 0; k < zero.size(); ++k) Z.col(k) = es.eigenvectors().col(zero[k]);
  return Z;
}

/// The same by sparse shift-invert subspace iteration (mechanics/gauged_sparse).
Eigen::MatrixXd sparse_zero_modes(const Packing& p, const std::vector<Term>& active, const std::vector<int>& dofs,
                                  double threshold) {
  const Eigen::SparseMatrix<double> H = restrict_to(hessian_sparse(active, p.n_dof()), dofs);
  FloppyParticles none;
  none.rattler.assign(p.N(), 0);
  const GaugeModes z = gauge_modes(p, dofs, none);
  return null_space_beyond_translations(H, z, threshold * std::max(largest_eigenvalue_magnitude(H), 1e-300));
}

}  // namespace

FloppyParticles find_floppy_particles(const Packing& p, const std::vector<Term>& active,
                                      const RattlerOptions& opt) {
  FloppyParticles f;
  f.rattler.assign(p.N(), 0);
  f.slider.assign(p.N(), 0);
  apply_count_rule(p, active, f);
  for (int round = 0; opt.use_null_space && round < p.N(); ++round) {
    const std::vector<int> dofs = non_rattler_dofs(p, f);
    const int n = static_cast<int>(dofs.size());
    f.n_sliders = 0;
    std::fill(f.slider.begin(), f.slider.end(), 0);
    f.extra_zero_modes = 0;
    if (n == 0) break;
    // The translations over the non-rattlers, and Z: an orthonormal basis of the other zero modes.
    const Eigen::MatrixXd T = translation_modes(p, dofs);
    const Eigen::MatrixXd Z = use_sparse(opt.linear_algebra, n)
                                  ? sparse_zero_modes(p, active, dofs, opt.zero_threshold)
                                  : dense_zero_modes(active, p.n_dof(), dofs, T, opt.zero_threshold);
    const int n_zero_modes = static_cast<int>(Z.cols());
    // Per-particle tests: all dofs in the null space -> rattler; axial translation -> slider.
    // Z is orthogonal to the lifted translations, so test the part of each vector orthogonal
    // to them (a single particle's motion has weight 1/N' on the global translations).
    auto in_null_space = [&](Eigen::VectorXd e) {
      e -= T * (T.transpose() * e);
      const double e2 = e.squaredNorm();
      return n_zero_modes > 0 && e2 > 0 && (Z.transpose() * e).squaredNorm() > (1.0 - 1e-6) * e2;
    };
    bool new_rattler = false;
    int a = 0;
    for (int i = 0; i < p.N(); ++i) {
      if (f.rattler[i]) continue;
      const int nd = p.dof_per_particle();
      bool all_free = n_zero_modes > 0;
      for (int c = 0; c < nd && all_free; ++c) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
        e[a + c] = 1.0;
        all_free = in_null_space(e);
      }
      if (all_free) {
        f.rattler[i] = 1;
        new_rattler = true;
      } else if (p.shape == Shape::circulo_line) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
        e[a] = std::cos(p.theta(i));
        e[a + 1] = std::sin(p.theta(i));
        if (in_null_space(e)) {
          f.slider[i] = 1;
          ++f.n_sliders;
        }
      }
      a += nd;
    }
    if (!new_rattler) {
      f.extra_zero_modes = n_zero_modes - f.n_sliders;
      break;
    }
    apply_count_rule(p, active, f);
  }
  f.n_rattlers = 0;
  for (char r : f.rattler) f.n_rattlers += r;
  return f;
}

}  // namespace phigamma
