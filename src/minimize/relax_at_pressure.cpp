// FIRE on the enthalpy with a box degree of freedom.
#include "minimize/relax_at_pressure.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "minimize/fire.hpp"
#include "minimize/packing_objective.hpp"
#include "minimize/saddle_step.hpp"
#include "minimize/trust_region.hpp"
#include "model/affine.hpp"
#include "model/crossings.hpp"
#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "model/terms.hpp"
#include "util/linear_algebra.hpp"
#include "util/sparse_eigen.hpp"

namespace phigamma {

namespace {

/// The enthalpy H = U + P_t A of a packing in the coordinates x = (q in units of the reference
/// box, s = ln(L / L_ref)): positions scale with the box, angles do not.
class Enthalpy {
 public:
  Enthalpy(const Packing& ref, double P_t) : m_ref(ref), m_work(ref), m_P(P_t), m_n(ref.n_dof()) {}

  /// x of the reference packing.
  Eigen::VectorXd start() const {
    Eigen::VectorXd x(m_n + 1);
    x.head(m_n) = m_ref.q;
    x[m_n] = 0.0;
    return x;
  }
  /// The packing at x (kept until the next call).
  const Packing& place(const Eigen::VectorXd& x) {
    const double lam = std::exp(x[m_n]);
    m_lam = lam;
    m_work.q = x.head(m_n);
    for (int i = 0; i < m_work.N(); ++i) {
      m_work.q[m_work.dof_x(i)] *= lam;
      m_work.q[m_work.dof_y(i)] *= lam;
    }
    m_work.box.L = m_ref.box.L * lam;
    return m_work;
  }
  /// H and its gradient in x at x (places the packing there); with_hessians keeps the terms'
  /// Hessians for dense_enthalpy_hessian(terms(), ...).
  double value(const Eigen::VectorXd& x, Eigen::VectorXd& g, bool with_hessians = false) {
    place(x);
    const double lam = m_lam;
    active_terms(m_work, m_nl.pairs(m_work), with_hessians, m_terms);
    gradient(m_terms, m_n, m_gq);
    g.resize(m_n + 1);
    g.head(m_n) = m_gq;
    for (int i = 0; i < m_work.N(); ++i) {
      g[m_work.dof_x(i)] *= lam;
      g[m_work.dof_y(i)] *= lam;
    }
    // dH/ds = dU/dln lambda (affine) + 2 P_t A = sum V' n.d + 2 P_t A.
    double dU = 0;
    for (const Term& t : m_terms) dU += t.dV * t.g.n.dot(t.d);
    g[m_n] = dU + 2.0 * m_P * m_work.box.area();
    return energy(m_terms) + m_P * m_work.box.area();
  }
  /// dq/dx at the placed packing.
  Eigen::VectorXd scale() const {
    Eigen::VectorXd sc = Eigen::VectorXd::Ones(m_n);
    for (int i = 0; i < m_work.N(); ++i) sc[m_work.dof_x(i)] = sc[m_work.dof_y(i)] = m_lam;
    return sc;
  }
  const Packing& placed() const { return m_work; }
  /// The active terms of the last value().
  const std::vector<Term>& terms() const { return m_terms; }
  int n() const { return m_n; }

 private:
  Packing m_ref, m_work;
  double m_P;
  int m_n;
  double m_lam = 1.0;  // L / L_ref of the placed packing
  NeighbourList m_nl;
  std::vector<Term> m_terms;  // storage kept between the calls
  Eigen::VectorXd m_gq;
};

/// The Hessian of the enthalpy in (x, s),
///   K = [[S H S, S Xi_lambda], [.., U_lambda lambda + 4 P_t A]],  S = diag(dq/dx),
/// from terms carrying Hessians (dense).
Eigen::MatrixXd dense_enthalpy_hessian(const std::vector<Term>& terms, int n, const Eigen::VectorXd& scale,
                                       const AffineDerivatives& ad, double four_PA) {
  const Eigen::MatrixXd H = hessian_dense(terms, n);
  Eigen::MatrixXd K(n + 1, n + 1);
  K.topLeftCorner(n, n) = scale.asDiagonal() * H * scale.asDiagonal();
  K.topRightCorner(n, 1) = scale.cwiseProduct(ad.Xi[1]);
  K.bottomLeftCorner(1, n) = K.topRightCorner(n, 1).transpose();
  K(n, n) = ad.d2U(1, 1) + four_PA;
  return K;
}

/// The direction of most negative curvature of the enthalpy Hessian K in (x, s), or an empty
/// vector if K has no eigenvalue below -1e-14 lambda_max. Large N: sparse, and the negative
/// direction nearest zero instead of the most negative one.
Eigen::VectorXd enthalpy_negative_direction(const std::vector<Term>& terms, int n, const Eigen::VectorXd& scale,
                                            const AffineDerivatives& ad, double four_PA) {
  if (!use_sparse(LinearAlgebra::automatic, n + 1)) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(dense_enthalpy_hessian(terms, n, scale, ad, four_PA));
    const double lmax = es.eigenvalues().cwiseAbs().maxCoeff();
    if (es.eigenvalues()[0] >= -1e-14 * lmax) return {};
    return es.eigenvectors().col(0);
  }
  const Eigen::SparseMatrix<double> H = hessian_sparse(terms, n);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(H.nonZeros() + 2 * n + 1);
  for (int k = 0; k < H.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(H, k); it; ++it)
      trip.emplace_back(it.row(), it.col(), scale[it.row()] * it.value() * scale[it.col()]);
  for (int a = 0; a < n; ++a) {
    const double b = scale[a] * ad.Xi[1][a];
    if (b == 0) continue;
    trip.emplace_back(a, n, b);
    trip.emplace_back(n, a, b);
  }
  trip.emplace_back(n, n, ad.d2U(1, 1) + four_PA);
  Eigen::SparseMatrix<double> K(n + 1, n + 1);
  K.setFromTriplets(trip.begin(), trip.end());
  const double lmax = largest_eigenvalue_magnitude(K);
  const NegativeCurvature nc = negative_curvature(K, 1e-12 * lmax);
  if (nc.negative == 0 || nc.value >= -1e-14 * lmax) return {};
  return nc.vector;
}

}  // namespace

RelaxResult relax_at_pressure(Packing& p, double P_t, const RelaxOptions& opt) {
  if (!(P_t > 0)) throw std::invalid_argument("target pressure must be positive");
  RelaxResult res;
  Enthalpy h(p, P_t);
  const int n = h.n();
  GradientObjective f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) { return h.value(x, g); };
  Eigen::VectorXd x = h.start();
  Eigen::VectorXd inv_m(n + 1);
  inv_m.head(n) = inverse_masses(p);
  // The box mode has stiffness ~ sum over contacts of (n.d)^2 / sigma^2 ~ 2N: unit frequency.
  inv_m[n] = 1.0 / (2.0 * p.N());
  FireOptions fo = opt.fire;
  fo.energy_tol = -1.0;  // the enthalpy never vanishes
  // Hand over to the caller's Newton corrector once forces are 1e-7 P_t (contact forces are
  // ~P_t sigma): close enough that Newton converges even next to the folds that end families.
  fo.force_tol = std::max(opt.fire.force_tol, 1e-7 * P_t);
  // Sliding along a collective zero mode with a tiny residual force never ends; stop early and
  // leave the rest to the caller's corrector.
  fo.max_iterations = std::min<long>(fo.max_iterations, 300000);
  FireResult fr;
  for (int attempt = 0; attempt < 8; ++attempt) {
    fr = fire_minimize(f, x, inv_m, fo);
    res.fire_iterations += fr.iterations;
    if (attempt == 7 || !std::isfinite(fr.energy)) break;  // never return a stepped, unrelaxed state
    // FIRE can stop near a saddle of the enthalpy whose negative curvature is ~P: check the
    // Hessian in (x, s) and step along its most negative direction if there is one (by the
    // enthalpy, else past the pair that blocks it: N = 6 disks, P_t = 1e-7, a disk pressed
    // between two collinear contacts and blocked within 9e-8 by a third).
    const Packing& work = h.place(x);
    const auto terms = active_terms(work, find_pair_images(work, 0.0, PairSearch::automatic), true);
    if (terms.empty()) break;
    const AffineDerivatives ad = affine_derivatives(terms, n);
    const Eigen::VectorXd v = enthalpy_negative_direction(terms, n, h.scale(), ad, 4.0 * P_t * work.box.area());
    if (v.size() == 0) break;
    Eigen::VectorXd g;
    const double a = saddle_step([&](double a) { return f(x + a * v, g); },
                                 [&](double a) { return h.place(x + a * v); });
    if (std::isnan(a)) break;
    x += a * v;
  }
  p = h.place(x);
  res.converged = fr.converged;
  res.max_force = fr.max_force;
  res.energy = energy(active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), false));
  res.jammed = res.energy >= opt.unjammed_energy_per_particle * p.N();
  if (!fr.converged) res.message = "FIRE at fixed pressure did not converge";
  return res;
}

namespace {

/// The trust-region objective of the enthalpy h (value, gradient and exact Hessian in (x, s)).
DenseObjective enthalpy_objective(std::shared_ptr<Enthalpy> h, double P_t) {
  return [h, P_t](const Eigen::VectorXd& x, DenseEvaluation& out) {
    out.value = h->value(x, out.gradient, true);
    const Packing& work = h->placed();
    if (has_crossed_segments(work)) {
      out.value = std::numeric_limits<double>::infinity();
      return;
    }
    const int n = h->n();
    const std::vector<Term>& terms = h->terms();
    out.roundoff = energy_roundoff(terms, work.box.L);
    out.gradient_roundoff = gradient_roundoff(terms, work.box.L);
    out.hessian = dense_enthalpy_hessian(terms, n, h->scale(), affine_derivatives(terms, n), 4.0 * P_t * work.box.area());
  };
}

}  // namespace

DenseObjective enthalpy_objective(const Packing& ref, double P_t) {
  return enthalpy_objective(std::make_shared<Enthalpy>(ref, P_t), P_t);
}

RelaxResult relax_at_pressure_trust_region(Packing& p, double P_t, const RelaxOptions& opt) {
  if (!(P_t > 0)) throw std::invalid_argument("target pressure must be positive");
  RelaxResult res;
  const auto h = std::make_shared<Enthalpy>(p, P_t);
  TrustRegionOptions to;
  to.gradient_tol = std::max(opt.fire.force_tol, 1e-7 * P_t);  // FIRE's tolerance in relax_at_pressure
  Eigen::VectorXd x = h->start();
  const TrustRegionResult tr = trust_region_minimize(enthalpy_objective(h, P_t), x, translation_gauge(p, h->n() + 1), to);
  p = h->place(x);
  res.converged = tr.converged;
  res.newton_iterations = tr.iterations;
  res.max_force = tr.max_gradient;
  res.energy = energy(active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), false));
  res.jammed = res.energy >= opt.unjammed_energy_per_particle * p.N();
  if (!tr.converged) res.message = "trust region at fixed pressure: " + tr.message;
  return res;
}

}  // namespace phigamma
