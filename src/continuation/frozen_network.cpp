// The frozen-network problem of a family.
#include "continuation/frozen_network.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "model/stress.hpp"

namespace phigamma {
namespace {

/// Indices of the eigenvalues by increasing magnitude: the first n_zero are the gauge modes.
std::vector<int> by_magnitude(const Eigen::VectorXd& lam) {
  std::vector<int> order(lam.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int c) { return std::abs(lam[a]) < std::abs(lam[c]); });
  return order;
}

/// Index of the smallest eigenvalue that is not one of the n_zero gauge modes (those of smallest
/// magnitude), or -1 if there is none.
int lowest_beyond_gauge(const Eigen::VectorXd& lam, int n_zero) {
  const std::vector<int> order = by_magnitude(lam);
  int lowest = -1;
  for (int k = std::min(n_zero, static_cast<int>(order.size())); k < static_cast<int>(order.size()); ++k) {
    if (lowest < 0 || lam[order[k]] < lam[lowest]) lowest = order[k];
  }
  return lowest;
}

}  // namespace

GaugedSolve gauged_solve(const Eigen::MatrixXd& M, const Eigen::MatrixXd& b, int n_zero) {
  GaugedSolve out;
  if (M.rows() != M.cols() || M.rows() != b.rows()) throw std::logic_error("gauged_solve: dimension mismatch");
  if (M.rows() == 0) {  // no backbone: nothing is held, nothing to follow
    out.min_eigenvalue = -std::numeric_limits<double>::infinity();
    out.x = Eigen::MatrixXd::Zero(0, b.cols());
    return out;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (M + M.transpose()));
  const Eigen::VectorXd& lam = es.eigenvalues();
  const int n = static_cast<int>(lam.size());
  const std::vector<int> order = by_magnitude(lam);
  std::vector<char> keep(n, 1);
  for (int k = 0; k < std::min(n_zero, n); ++k) keep[order[k]] = 0;
  out.min_eigenvalue = std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd c = es.eigenvectors().transpose() * b;
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(n, b.cols());
  for (int k = 0; k < n; ++k) {
    if (!keep[k]) continue;
    out.min_eigenvalue = std::min(out.min_eigenvalue, lam[k]);
    y.row(k) = c.row(k) / lam[k];
  }
  out.x = es.eigenvectors() * y;
  out.zero_modes.resize(n, std::min(n_zero, n));
  for (int k = 0; k < std::min(n_zero, n); ++k) out.zero_modes.col(k) = es.eigenvectors().col(order[k]);
  return out;
}

Eigen::MatrixXd gauged_solve(const Eigen::MatrixXd& M, const Eigen::MatrixXd& b, const Eigen::MatrixXd& Z) {
  // M restricted to the complement of span(Z) = (M + c Z Z^T)^-1 there; one LDLT instead of an
  // eigendecomposition (c of the order of M's diagonal keeps the sum well conditioned).
  const double c = std::max(M.diagonal().cwiseAbs().maxCoeff(), 1e-300);
  // Ms = (M + M^T) / 2 + c Z Z^T, entry by entry in the order Eigen's product kernel sums them
  // (its general product costs more than the sum itself for the few columns of Z).
  // Ms and the factorisation in buffers of this thread (the corrector solves at every iteration).
  thread_local Eigen::MatrixXd Ms;
  thread_local Eigen::LDLT<Eigen::MatrixXd> ldlt;
  const int n = static_cast<int>(M.rows()), k = static_cast<int>(Z.cols());
  Ms.resize(n, n);
  const double *m = M.data(), *z = Z.data();
  double* o = Ms.data();
  for (int b = 0; b < n; ++b) {
    for (int a = 0; a < n; ++a) {
      double zz = 0;
      for (int i = 0; i < k; ++i) zz += z[a + i * n] * z[b + i * n];
      o[a + b * n] = 0.5 * (m[a + b * n] + m[b + a * n]) + c * zz;
    }
  }
  ldlt.compute(Ms);
  Eigen::MatrixXd x = ldlt.solve(b - Z * (Z.transpose() * b));
  return x - Z * (Z.transpose() * x);
}

double gauged_min_eigenvalue(const Eigen::MatrixXd& M, int n_zero) {
  if (M.rows() == 0) return -std::numeric_limits<double>::infinity();
  // The same eigenvalues as gauged_solve's decomposition (eigenvectors do not change them).
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly);
  const int lowest = lowest_beyond_gauge(es.eigenvalues(), n_zero);
  return lowest < 0 ? std::numeric_limits<double>::infinity() : es.eigenvalues()[lowest];
}

namespace {

/// The loop of projected() for K = T.cols() columns: the operations, in the order, of
///   v = H(a, b); for i: { v -= T(a, i) W(b, i) + W(a, i) T(b, i); for j: v += T(a, i) S(i, j) T(b, j); }
/// on raw column-major storage (K = 2, the translations, is unrolled by the compiler).
template <int K>
void project_into(const Eigen::MatrixXd& H, const double* t, const double* w, const double* s, int n, int k,
                  double* o) {
  const int kk = K > 0 ? K : k;
  for (int b = 0; b < n; ++b) {
    for (int a = b; a < n; ++a) {
      double v = H(a, b);
      for (int i = 0; i < kk; ++i) {
        const double tai = t[a + i * n];
        v -= tai * w[b + i * n] + w[a + i * n] * t[b + i * n];
        for (int j = 0; j < kk; ++j) v += tai * s[i + j * kk] * t[b + j * n];
      }
      o[a + b * n] = o[b + a * n] = v;
    }
  }
}

/// Pi H Pi with Pi = I - T T^T (T: orthonormal columns), as H - T W^T - W T^T + T (T^T W) T^T
/// with W = H T: matrix-vector products only (two dense n x n products cost more at small n).
/// H is symmetric; the result is made exactly symmetric.
Eigen::MatrixXd projected(const Eigen::MatrixXd& H, const Eigen::MatrixXd& T) {
  const int n = static_cast<int>(H.rows()), k = static_cast<int>(T.cols());
  Eigen::MatrixXd W(n, k);
  for (int j = 0; j < k; ++j) W.col(j).noalias() = H * T.col(j);
  const Eigen::MatrixXd S = T.transpose() * W;
  Eigen::MatrixXd out(n, n);
  if (k == 2) {
    project_into<2>(H, T.data(), W.data(), S.data(), n, k, out.data());
  } else {
    project_into<0>(H, T.data(), W.data(), S.data(), n, k, out.data());
  }
  return out;
}

}  // namespace

FrozenNetwork::FrozenNetwork(const Packing& p, Network backbone, FloppyParticles floppy, LinearAlgebra la)
    : m_network(std::move(backbone)),
      m_constraints(count_contacts(m_network, p.shape).constraints),
      m_floppy(std::move(floppy)) {
  m_dofs = non_rattler_dofs(p, m_floppy);
  const int n = static_cast<int>(m_dofs.size());
  m_sparse = n > 0 && use_sparse(la, n, m_floppy.extra_zero_modes);
  if (m_sparse) m_gauge = gauge_modes(p, m_dofs, m_floppy);
  m_translations = translation_modes(p, m_dofs);
  m_all_dofs = n == p.n_dof();  // non_rattler_dofs is sorted: then it is 0 .. n_dof - 1
}

FrozenNetwork FrozenNetwork::of_state(const Packing& p, double min_overlap, LinearAlgebra la) {
  std::vector<Term> terms = active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), true);
  double largest = 0;
  for (const Term& t : terms) largest = std::max(largest, t.sigma - t.g.r);
  std::erase_if(terms, [&](const Term& t) { return t.sigma - t.g.r <= min_overlap * largest; });
  RattlerOptions ro;
  ro.linear_algebra = la;
  FloppyParticles floppy = find_floppy_particles(p, terms, ro);
  Network backbone = network_of(backbone_terms(terms, floppy));
  return FrozenNetwork(p, std::move(backbone), std::move(floppy), la);
}

FrozenEvaluation FrozenNetwork::evaluate(const Packing& p) const {
  FrozenEvaluation e;
  evaluate(p, true, e);
  return e;
}

void FrozenNetwork::evaluate(const Packing& p, bool with_affine, FrozenEvaluation& e) const {
  frozen_terms(p, m_network.terms, true, e.terms);
  e.U = energy(e.terms);
  e.P = pressure(e.terms, p.box);
  e.Sigma = shear_stress(e.terms, p.box);
  const int n = static_cast<int>(m_dofs.size());
  // Without rattlers the free dofs are all of q, in order: assembled in place.
  if (m_all_dofs) {
    gradient(e.terms, p.n_dof(), e.g);
  } else {
    const Eigen::VectorXd g = gradient(e.terms, p.n_dof());
    e.g.resize(n);
    for (int a = 0; a < n; ++a) e.g[a] = g[m_dofs[a]];
  }
  e.has_affine = false;
  if (with_affine) complete(p, e);
  if (m_sparse) {
    e.Hs = restrict_to(hessian_sparse(e.terms, p.n_dof()), m_dofs);
    return;
  }
  if (m_all_dofs) {
    hessian_dense(e.terms, p.n_dof(), HessianPart::full, e.H);
    return;
  }
  const Eigen::MatrixXd H = hessian_dense(e.terms, p.n_dof());
  e.H.resize(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) e.H(a, b) = H(m_dofs[a], m_dofs[b]);
}

void FrozenNetwork::complete(const Packing& p, FrozenEvaluation& e) const {
  if (e.has_affine) return;
  const int n = static_cast<int>(m_dofs.size());
  affine_derivatives(e.terms, p.n_dof(), e.affine);
  e.Xi.resize(n, 2);
  for (int a = 0; a < n; ++a) {
    e.Xi(a, 0) = e.affine.Xi[0][m_dofs[a]];
    e.Xi(a, 1) = e.affine.Xi[1][m_dofs[a]];
  }
  e.has_affine = true;
}

Eigen::MatrixXd FrozenNetwork::translation_gauge(PathKind kind) const {
  const int n = static_cast<int>(m_dofs.size());
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(n + (kind == PathKind::pressure ? 1 : 0), 2);
  Z.topRows(n) = m_translations;
  return Z;
}

Eigen::VectorXd FrozenNetwork::without_translations(const Eigen::VectorXd& v) const {
  return v - m_translations * (m_translations.transpose() * v);
}

Eigen::MatrixXd FrozenNetwork::stability_matrix(const Packing& p, PathKind kind,
                                                const FrozenEvaluation& e, double P_target) const {
  const int n = static_cast<int>(m_dofs.size());
  if (kind != PathKind::pressure) return projected(e.H, m_translations);
  // Enthalpy E = U + P_t A in (q, ln lambda): dE/dln lambda = U_lambda + 2 P_t A.
  // Pressure paths (the jamming line, a small part of a map's cost) keep the dense projector
  // products. With projected() here, the corrector on one N = 6, R = 1.5 test path (P_t = 1e-5,
  // seed 4) converged 7e-10 past a fold, at lambda_min = -6e-13 (inside the crossing tolerance),
  // and the engine took that for a state of the family; whether such a solve converges is
  // decided by round-off, so this is a choice of rounding, not a more accurate form.
  const Eigen::MatrixXd Pi = Eigen::MatrixXd::Identity(n, n) - m_translations * m_translations.transpose();
  Eigen::MatrixXd K(n + 1, n + 1);
  K.topLeftCorner(n, n) = Pi * e.H * Pi;
  K.topRightCorner(n, 1) = Pi * e.Xi.col(1);
  K.bottomLeftCorner(1, n) = (Pi * e.Xi.col(1)).transpose();
  K(n, n) = e.affine.d2U(1, 1) + 4.0 * P_target * p.box.area();
  return K;
}

GaugedSparseMatrix FrozenNetwork::sparse_stability_matrix(const Packing& p, PathKind kind,
                                                          const FrozenEvaluation& e, double P_target) const {
  if (kind != PathKind::pressure) return GaugedSparseMatrix(e.Hs, m_gauge);
  return GaugedSparseMatrix(e.Hs, m_gauge, e.Xi.col(1), e.affine.d2U(1, 1) + 4.0 * P_target * p.box.area());
}

double FrozenNetwork::stability(const Packing& p, PathKind kind, const FrozenEvaluation& e) const {
  if (m_sparse) return sparse_stability_matrix(p, kind, e, e.P).min_eigenvalue();
  return gauged_min_eigenvalue(stability_matrix(p, kind, e, e.P), gauge_mode_count());
}

CorrectorResult FrozenNetwork::correct(Packing& p, PathKind kind, double P_target, FrozenEvaluation* at_end,
                                       bool quick_floor) const {
  CorrectorResult res;
  const int n = static_cast<int>(m_dofs.size());
  const int n_zero = gauge_mode_count();
  // Merit in force units: max |dU/dq| and, for pressure paths, |P - P_t| L.
  auto merit = [&](const FrozenEvaluation& e, const Packing& s) {
    const double r = n > 0 ? e.g.cwiseAbs().maxCoeff() : 0.0;
    return kind == PathKind::pressure ? std::max(r, std::abs(e.P - P_target) * s.box.L) : r;
  };
  // The iterations need the affine derivatives only for the scaling unknown of pressure paths.
  const bool with_affine = kind == PathKind::pressure;
  FrozenEvaluation local;
  FrozenEvaluation& e = at_end != nullptr ? *at_end : local;
  evaluate(p, with_affine, e);
  double m = merit(e, p);
  double best = m;
  int stalled = 0;
  Eigen::MatrixXd zero_modes;
  double last_step = std::numeric_limits<double>::infinity();
  // Without sliders the gauge modes are the two translations, exact null vectors of K (a zero
  // for the scaling unknown of pressure paths): every step is then one LDLT solve.
  const bool translations_only = n_zero == 2 && n > 0;
  if (translations_only) zero_modes = translation_gauge(kind);
  // The best iterate is kept: next to a fold K is nearly singular, and a Newton step from a state
  // already at the round-off floor can throw it far off.
  // (Only q and the box change here; the evaluation of the best state is redone if it is restored.)
  Eigen::VectorXd best_q = p.q;
  Box best_box = p.box;
  double best_merit = m;
  for (int it = 0; it < 40; ++it) {
    res.iterations = it;
    if (m < 1e-16) break;
    if (m < 0.5 * best) {
      best = m;
      stalled = 0;
    } else if (++stalled >= (m < 1e-14 && quick_floor ? 1 : m < 1e-13 ? 2 : 4)) {
      break;  // at the round-off floor (~1e-15 in force units)
    }
    const double A = p.box.area();
    Eigen::VectorXd rhs(n + (kind == PathKind::pressure ? 1 : 0));
    rhs.head(n) = -without_translations(e.g);
    if (kind == PathKind::pressure) rhs[n] = -(e.affine.dU[1] + 2.0 * P_target * A);
    Eigen::MatrixXd step;
    if (m_sparse) {
      step = sparse_stability_matrix(p, kind, e, P_target).solve(rhs);
    } else if (!translations_only && (zero_modes.cols() == 0 || !(last_step < 1e-6))) {
      // The gauge modes (translations, sliders) come from an eigendecomposition; once the steps
      // are small (the state, and so its slider modes, hardly moves) they are reused and the
      // step is one LDLT solve in their complement.
      GaugedSolve sol = gauged_solve(stability_matrix(p, kind, e, P_target), rhs, n_zero);
      step = std::move(sol.x);
      zero_modes = std::move(sol.zero_modes);
    } else {
      step = gauged_solve(stability_matrix(p, kind, e, P_target), rhs, zero_modes);
    }
    last_step = step.cwiseAbs().maxCoeff();
    const Eigen::MatrixXd& x = step;
    // Full Newton steps: near a fold the merit may rise for a step or two before the quadratic
    // convergence sets in (a backtracking search was tried and crawls there instead).
    for (int a = 0; a < n; ++a) p.q[m_dofs[a]] += x(a, 0);
    if (kind == PathKind::pressure) apply_scaling(p, std::exp(std::clamp(x(n, 0), -0.01, 0.01)));
    evaluate(p, with_affine, e);
    m = merit(e, p);
    if (!std::isfinite(m)) break;
    if (m < best_merit) {
      best_merit = m;
      best_q = p.q;
      best_box = p.box;
    }
  }
  if (!(m <= best_merit)) {
    p.q = best_q;
    p.box = best_box;
    evaluate(p, with_affine, e);
  }
  if (at_end != nullptr) complete(p, e);
  res.residual = n > 0 ? e.g.cwiseAbs().maxCoeff() : 0.0;
  if (kind == PathKind::pressure) res.pressure_error = std::abs(e.P - P_target) / P_target;
  // P carries an absolute round-off of ~1e-16 sigma_s in each overlap (r is ~1, the overlap ~P):
  // relative 1e-10 is reachable for P >~ 1e-5, below that the floor is ~1e-15 absolute.
  res.converged = res.residual < 1e-12 &&
                  (kind != PathKind::pressure || res.pressure_error * P_target < 1e-10 * P_target + 2e-15);
  return res;
}

Tangent FrozenNetwork::tangent(const Packing& p, PathKind kind, const FrozenEvaluation& e,
                               bool with_min_eigenvalue) const {
  Tangent t;
  const int n = static_cast<int>(m_dofs.size());
  const int n_zero = gauge_mode_count();
  t.v = Eigen::VectorXd::Zero(p.n_dof());
  Eigen::VectorXd rhs(n + (kind == PathKind::pressure ? 1 : 0));
  switch (kind) {
    case PathKind::phi:  // tau = gamma at fixed box size
      t.dgamma = 1.0;
      rhs = -without_translations(e.Xi.col(0));
      break;
    case PathKind::gamma: {  // tau = phi: ln lambda = -ln(phi)/2
      t.dlnlambda = -1.0 / (2.0 * packing_fraction(p));
      rhs = -without_translations(e.Xi.col(1)) * t.dlnlambda;
      break;
    }
    case PathKind::pressure:  // tau = gamma, ln lambda free, P fixed
      t.dgamma = 1.0;
      rhs.head(n) = -without_translations(e.Xi.col(0));
      rhs[n] = -e.affine.d2U(1, 0);
      break;
  }
  Eigen::VectorXd x;
  if (m_sparse) {
    const GaugedSparseMatrix K = sparse_stability_matrix(p, kind, e, e.P);
    x = K.solve(rhs);
    t.min_eigenvalue = with_min_eigenvalue ? K.min_eigenvalue() : std::numeric_limits<double>::quiet_NaN();
  } else if (n_zero == 2 && n > 0) {
    // The gauge modes are the translations, exact null vectors: one LDLT in their complement,
    // and lambda_min from the eigenvalues alone (no eigenvectors: several times cheaper).
    const Eigen::MatrixXd K = stability_matrix(p, kind, e, e.P);
    x = gauged_solve(K, rhs, translation_gauge(kind)).col(0);
    t.min_eigenvalue = with_min_eigenvalue ? gauged_min_eigenvalue(K, n_zero) : std::numeric_limits<double>::quiet_NaN();
  } else {
    const GaugedSolve s = gauged_solve(stability_matrix(p, kind, e, e.P), rhs, n_zero);
    x = s.x.col(0);
    t.min_eigenvalue = s.min_eigenvalue;
  }
  for (int a = 0; a < n; ++a) t.v[m_dofs[a]] = x[a];
  if (kind == PathKind::pressure) t.dlnlambda = x[n];
  return t;
}

Tangent FrozenNetwork::unstable_mode(const Packing& p, PathKind kind, const FrozenEvaluation& e) const {
  Tangent t;
  const int n = static_cast<int>(m_dofs.size());
  if (m_sparse || n == 0) return t;
  const Eigen::MatrixXd K = stability_matrix(p, kind, e, e.P);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (K + K.transpose()));
  const int lowest = lowest_beyond_gauge(es.eigenvalues(), gauge_mode_count());
  if (lowest < 0 || !(es.eigenvalues()[lowest] < 0)) return t;
  const Eigen::VectorXd x = es.eigenvectors().col(lowest);
  t.v = Eigen::VectorXd::Zero(p.n_dof());
  for (int a = 0; a < n; ++a) t.v[m_dofs[a]] = x[a];
  if (kind == PathKind::pressure) t.dlnlambda = x[n];
  t.min_eigenvalue = es.eigenvalues()[lowest];
  return t;
}

void FrozenNetwork::predict(Packing& p, PathKind, const Tangent& t, double dtau) {
  p.q += dtau * t.v;
  if (t.dgamma != 0) apply_shear(p, dtau * t.dgamma);
  if (t.dlnlambda != 0) apply_scaling(p, std::exp(dtau * t.dlnlambda));
}

}  // namespace phigamma
