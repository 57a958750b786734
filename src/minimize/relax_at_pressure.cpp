// FIRE on the enthalpy with a box degree of freedom.
#include "minimize/relax_at_pressure.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "minimize/fire.hpp"
#include "minimize/packing_objective.hpp"
#include "minimize/saddle_step.hpp"
#include "model/affine.hpp"
#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "model/terms.hpp"
#include "util/linear_algebra.hpp"
#include "util/sparse_eigen.hpp"

namespace phigamma {

namespace {

/// The direction of most negative curvature of the enthalpy Hessian in (x, s),
///   K = [[S H S, S Xi_lambda], [.., U_lambda lambda + 4 P_t A]],  S = diag(dq/dx),
/// or an empty vector if K has no eigenvalue below -1e-14 lambda_max. Large N: sparse, and the
/// negative direction nearest zero instead of the most negative one.
Eigen::VectorXd enthalpy_negative_direction(const std::vector<Term>& terms, int n, const Eigen::VectorXd& scale,
                                            const AffineDerivatives& ad, double four_PA) {
  if (!use_sparse(LinearAlgebra::automatic, n + 1)) {
    const Eigen::MatrixXd H = hessian_dense(terms, n);
    Eigen::MatrixXd K(n + 1, n + 1);
    K.topLeftCorner(n, n) = scale.asDiagonal() * H * scale.asDiagonal();
    K.topRightCorner(n, 1) = scale.cwiseProduct(ad.Xi[1]);
    K.bottomLeftCorner(1, n) = K.topRightCorner(n, 1).transpose();
    K(n, n) = ad.d2U(1, 1) + four_PA;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(K);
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
  const Packing ref = p;  // x = (q in units of the reference box, s = ln(L / L_ref))
  const int n = p.n_dof();
  NeighbourList nl;
  Packing work = p;
  auto place = [&](const Eigen::VectorXd& x) {
    const double lam = std::exp(x[n]);
    work.q = x.head(n);
    for (int i = 0; i < work.N(); ++i) {
      work.q[work.dof_x(i)] *= lam;
      work.q[work.dof_y(i)] *= lam;
    }
    work.box.L = ref.box.L * lam;
  };
  std::vector<Term> fire_terms;  // storage kept between the calls of FIRE
  Eigen::VectorXd gq;
  GradientObjective f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    place(x);
    const double lam = std::exp(x[n]);
    active_terms(work, nl.pairs(work), false, fire_terms);
    gradient(fire_terms, n, gq);
    g.resize(n + 1);
    g.head(n) = gq;
    for (int i = 0; i < work.N(); ++i) {
      g[work.dof_x(i)] *= lam;
      g[work.dof_y(i)] *= lam;
    }
    // dH/ds = dU/dln lambda (affine) + 2 P_t A = sum V' n.d + 2 P_t A.
    double dU = 0;
    for (const Term& t : fire_terms) dU += t.dV * t.g.n.dot(t.d);
    g[n] = dU + 2.0 * P_t * work.box.area();
    return energy(fire_terms) + P_t * work.box.area();
  };
  Eigen::VectorXd x(n + 1);
  x.head(n) = ref.q;
  x[n] = 0.0;
  Eigen::VectorXd inv_m(n + 1);
  inv_m.head(n) = inverse_masses(ref);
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
    place(x);
    const double lam = std::exp(x[n]);
    const auto terms = active_terms(work, find_pair_images(work, 0.0, PairSearch::automatic), true);
    if (terms.empty()) break;
    const AffineDerivatives ad = affine_derivatives(terms, n);
    Eigen::VectorXd scale = Eigen::VectorXd::Ones(n);  // dq/dx: positions scale with the box
    for (int i = 0; i < work.N(); ++i) scale[work.dof_x(i)] = scale[work.dof_y(i)] = lam;
    const Eigen::VectorXd v = enthalpy_negative_direction(terms, n, scale, ad, 4.0 * P_t * work.box.area());
    if (v.size() == 0) break;
    Eigen::VectorXd g;
    const double a = saddle_step([&](double a) { return f(x + a * v, g); },
                                 [&](double a) {
                                   place(x + a * v);
                                   return work;
                                 });
    if (std::isnan(a)) break;
    x += a * v;
  }
  place(x);
  p = work;
  res.converged = fr.converged;
  res.max_force = fr.max_force;
  res.energy = energy(active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), false));
  res.jammed = res.energy >= opt.unjammed_energy_per_particle * p.N();
  if (!fr.converged) res.message = "FIRE at fixed pressure did not converge";
  return res;
}

}  // namespace phigamma
