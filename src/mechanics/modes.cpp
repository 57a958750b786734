// Mode decomposition, classification and isostatic counting.
#include "mechanics/modes.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "mechanics/rattlers.hpp"
#include "model/contact_network.hpp"
#include "model/energy.hpp"

namespace phigamma {

std::string to_string(ModeKind k) {
  switch (k) {
    case ModeKind::translation: return "translation";
    case ModeKind::rattler: return "rattler";
    case ModeKind::slider: return "slider";
    case ModeKind::zero: return "zero";
    case ModeKind::quartic: return "quartic";
    case ModeKind::normal: return "normal";
  }
  return "?";
}

namespace {

/// M restricted to dofs, with the translations of those dofs lifted by lift * T T^T.
Eigen::MatrixXd restricted(const Eigen::MatrixXd& M, const std::vector<int>& dofs, int dpp,
                           double lift) {
  const int n = static_cast<int>(dofs.size());
  Eigen::MatrixXd R(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) R(a, b) = M(dofs[a], dofs[b]);
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, 2);
  for (int a = 0; a < n; ++a) {
    const int c = dofs[a] % dpp;
    if (c < 2) T(a, c) = 1.0;
  }
  if (n > 0) {
    T.col(0).normalize();
    T.col(1).normalize();
  }
  R += lift * T * T.transpose();
  return R;
}

}  // namespace

IsostaticCount isostatic_count(const Packing& p, const std::vector<Term>& terms,
                               const FloppyParticles& floppy, double zero_threshold) {
  IsostaticCount c;
  c.contacts = count_contacts(network_of(backbone_terms(terms, floppy)), p.shape).constraints;
  c.rattlers = floppy.n_rattlers;
  c.sliders = floppy.n_sliders;
  const std::vector<int> dofs = non_rattler_dofs(p, floppy);
  if (!dofs.empty()) {
    const Eigen::MatrixXd Hs = hessian_dense(terms, p.n_dof(), HessianPart::stiffness);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es0(restricted(Hs, dofs, p.dof_per_particle(), 0.0),
                                                       Eigen::EigenvaluesOnly);
    const double lmax = std::max(es0.eigenvalues().cwiseAbs().maxCoeff(), 1e-300);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(restricted(Hs, dofs, p.dof_per_particle(), lmax),
                                                      Eigen::EigenvaluesOnly);
    int nullity = 0;
    for (int k = 0; k < es.eigenvalues().size(); ++k) {
      if (std::abs(es.eigenvalues()[k]) <= zero_threshold * lmax) ++nullity;
    }
    c.quartic_modes = nullity - c.sliders;  // translations are lifted, not counted
  }
  const int d = 2, d_f = p.dof_per_particle();
  c.n_c0 = d_f * (p.N() - c.rattlers) - c.sliders - d + 1;
  c.expected = c.n_c0 - c.quartic_modes;
  return c;
}

ModeAnalysis analyse_modes(const Packing& p, const std::vector<Term>& terms, const ModeOptions& opt) {
  ModeAnalysis m;
  RattlerOptions ro;
  ro.zero_threshold = opt.zero_threshold;
  m.floppy = find_floppy_particles(p, terms, ro);
  m.count = isostatic_count(p, terms, m.floppy, opt.zero_threshold);
  const int n = p.n_dof();
  Eigen::VectorXd w(n);  // M^-1/2
  for (int i = 0; i < p.N(); ++i) {
    w[p.dof_x(i)] = w[p.dof_y(i)] = 1.0;
    if (p.dof_theta(i) >= 0) w[p.dof_theta(i)] = 1.0 / std::sqrt(capsule_inertia(p.sigma[i], p.half_length[i]));
  }
  const Eigen::MatrixXd H = hessian_dense(terms, n);
  const Eigen::MatrixXd Hs = hessian_dense(terms, n, HessianPart::stiffness);
  const Eigen::MatrixXd D = w.asDiagonal() * H * w.asDiagonal();
  const Eigen::MatrixXd Ds = w.asDiagonal() * Hs * w.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (D + D.transpose()));
  m.eigenvalues = es.eigenvalues();
  m.eigenvectors = es.eigenvectors();
  const double lmax = std::max(m.eigenvalues.cwiseAbs().maxCoeff(), 1e-300);
  const double tau = opt.zero_threshold * lmax;

  m.kind.assign(n, ModeKind::normal);
  m.stiffness_fraction.resize(n);
  // The null space is degenerate, so its eigenvectors are an arbitrary basis: replace it by a
  // structured orthonormal basis - translations, rattler dofs, slider axes, then the rest - and
  // label each vector by where it came from.
  std::vector<int> null_modes, candidates;
  for (int k = 0; k < n; ++k) (std::abs(m.eigenvalues[k]) <= tau ? null_modes : candidates).push_back(k);
  if (!null_modes.empty()) {
    Eigen::MatrixXd Z(n, null_modes.size());
    for (size_t k = 0; k < null_modes.size(); ++k) Z.col(k) = m.eigenvectors.col(null_modes[k]);
    std::vector<std::pair<Eigen::VectorXd, ModeKind>> seeds;
    Eigen::VectorXd tx_nr = Eigen::VectorXd::Zero(n), ty_nr = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < p.N(); ++i) {
      if (m.floppy.rattler[i]) continue;
      tx_nr[p.dof_x(i)] = ty_nr[p.dof_y(i)] = 1.0;
    }
    seeds.emplace_back(tx_nr, ModeKind::translation);
    seeds.emplace_back(ty_nr, ModeKind::translation);
    for (int i = 0; i < p.N(); ++i) {
      if (!m.floppy.rattler[i]) continue;
      for (int d : {p.dof_x(i), p.dof_y(i), p.dof_theta(i)}) {
        if (d < 0) continue;
        Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
        e[d] = 1.0;
        seeds.emplace_back(e, ModeKind::rattler);
      }
    }
    for (int i = 0; i < p.N(); ++i) {
      if (!m.floppy.slider[i]) continue;
      Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
      e[p.dof_x(i)] = std::cos(p.theta(i));
      e[p.dof_y(i)] = std::sin(p.theta(i));
      seeds.emplace_back(e, ModeKind::slider);
    }
    for (size_t k = 0; k < null_modes.size(); ++k) seeds.emplace_back(Z.col(k), ModeKind::zero);
    size_t filled = 0;
    for (auto& [v0, kind] : seeds) {
      if (filled == null_modes.size()) break;
      // Mass-weighted seed, projected into the null space, orthogonalised against those taken.
      Eigen::VectorXd v = kind == ModeKind::zero ? v0 : Eigen::VectorXd(v0.cwiseQuotient(w));
      v = Z * (Z.transpose() * v);
      for (size_t k = 0; k < filled; ++k) {
        const Eigen::VectorXd u = m.eigenvectors.col(null_modes[k]);
        v -= u * u.dot(v);
      }
      if (v.norm() < 1e-6) continue;
      m.eigenvectors.col(null_modes[filled]) = v.normalized();
      m.kind[null_modes[filled]] = kind;
      ++filled;
    }
  }
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd v = m.eigenvectors.col(k);
    const double vHv = v.dot(D * v);
    m.stiffness_fraction[k] = std::abs(vHv) > 0 ? v.dot(Ds * v) / vHv : 0.0;
  }
  // The N_q non-zero modes with the smallest stiffness share are the quartic modes.
  std::sort(candidates.begin(), candidates.end(),
            [&](int a, int b) { return m.stiffness_fraction[a] < m.stiffness_fraction[b]; });
  for (int k = 0; k < std::min<int>(m.count.quartic_modes, candidates.size()); ++k) {
    m.kind[candidates[k]] = ModeKind::quartic;
  }
  return m;
}

}  // namespace phigamma
