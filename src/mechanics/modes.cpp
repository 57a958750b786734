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

  // Reference vectors in mass-weighted coordinates: translations, slider axes, rattler dofs.
  Eigen::VectorXd tx = Eigen::VectorXd::Zero(n), ty = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd on_rattler = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < p.N(); ++i) {
    tx[p.dof_x(i)] = ty[p.dof_y(i)] = 1.0;
    if (m.floppy.rattler[i]) {
      on_rattler[p.dof_x(i)] = on_rattler[p.dof_y(i)] = 1.0;
      if (p.dof_theta(i) >= 0) on_rattler[p.dof_theta(i)] = 1.0;
    }
  }
  tx.normalize();
  ty.normalize();
  m.kind.assign(n, ModeKind::normal);
  m.stiffness_fraction.resize(n);
  std::vector<int> candidates;  // non-zero modes, to pick the quartic ones
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd v = m.eigenvectors.col(k);
    const double vHv = v.dot(D * v);
    m.stiffness_fraction[k] = std::abs(vHv) > 0 ? v.dot(Ds * v) / vHv : 0.0;
    const double wt = std::pow(v.dot(tx), 2) + std::pow(v.dot(ty), 2);
    const double wr = v.cwiseProduct(on_rattler).squaredNorm();
    double ws = 0;
    for (int i = 0; i < p.N(); ++i) {
      if (!m.floppy.slider[i]) continue;
      const double th = p.theta(i);
      ws += std::pow(v[p.dof_x(i)] * std::cos(th) + v[p.dof_y(i)] * std::sin(th), 2);
    }
    if (std::abs(m.eigenvalues[k]) <= tau) {
      m.kind[k] = wt > 0.5 ? ModeKind::translation
                 : wr > 0.5 ? ModeKind::rattler
                 : ws > 0.5 ? ModeKind::slider
                            : ModeKind::zero;
    } else {
      candidates.push_back(k);
    }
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
