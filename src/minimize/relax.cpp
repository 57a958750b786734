// FIRE + Newton relaxation of a packing.
#include "minimize/relax.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "minimize/packing_objective.hpp"
#include "minimize/saddle_step.hpp"
#include "minimize/slides.hpp"
#include "minimize/trust_region.hpp"
#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "model/terms.hpp"
#include "util/linear_algebra.hpp"
#include "util/sparse_eigen.hpp"

namespace phigamma {
namespace {

double mean_contact_force(const Packing& p, NeighbourList& nl) {
  const auto terms = active_terms(p, nl.pairs(p), false);
  if (terms.empty()) return 0.0;
  double s = 0;
  for (const Term& t : terms) s += std::abs(t.dV);
  return s / static_cast<double>(terms.size());
}

}  // namespace

/// Near a saddle of a barely stable packing the negative curvature is ~P, so FIRE leaves it only
/// exponentially slowly; step along the most negative Hessian eigenvector instead (lowering_step).
/// Returns false if there is no such step.
bool escape_saddle(Packing& p, NeighbourList& nl, const GradientObjective& f) {
  const auto terms = active_terms(p, nl.pairs(p), true);
  Eigen::VectorXd v;
  if (!use_sparse(LinearAlgebra::automatic, p.n_dof())) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(hessian_dense(terms, p.n_dof()));
    // Zero modes (translations, rattlers) come out at +-1e-16 of the largest eigenvalue: a
    // "negative" one of those is no saddle, and a step along it (a translation) lowers the energy
    // only by round-off, after which Newton repeats the same failure. The threshold is the sparse
    // branch's.
    if (es.eigenvalues()[0] >= -1e-12 * es.eigenvalues().cwiseAbs().maxCoeff()) return false;
    v = es.eigenvectors().col(0);
  } else {  // large N: the negative direction nearest zero (rattlers and translations are zero modes)
    const Eigen::SparseMatrix<double> H = hessian_sparse(terms, p.n_dof());
    const NegativeCurvature nc = negative_curvature(H, 1e-12 * largest_eigenvalue_magnitude(H));
    if (nc.negative == 0) return false;
    v = nc.vector;
  }
  Eigen::VectorXd g;
  // Not blocking_pair_step as well: at the fixed box it changed the N = 6, R = 2 map (P by up to
  // 4e-10 relative, the networks of 24 column events) and three more of the twenty 41 x 101 R = 2
  // jamming lines of seeds 1-20 then stopped in FIRE stalls.
  const double a = lowering_step([&](double a) { return f(p.q + a * v, g); });
  if (std::isnan(a)) return false;
  p.q += a * v;
  return true;
}

RelaxResult relax(Packing& p, const RelaxOptions& opt) {
  RelaxResult res;
  NeighbourList nl;
  const auto gobj = gradient_objective(p, nl);
  const Eigen::VectorXd inv_m = inverse_masses(p);
  const double e_unjammed = opt.unjammed_energy_per_particle * p.N();
  DenseHessian hessian;
  if (opt.soft_mode_slides && p.n_dof() <= kSoftSlideDofLimit) {
    hessian = [&](const Eigen::VectorXd& q) {
      Packing at = p;
      at.q = q;
      return hessian_dense(active_terms(at, nl.pairs(at), true), at.n_dof());
    };
  }

  // Newton from the current state; a minimum it converges to is taken (true) if `accept` agrees.
  NewtonResult nr;
  auto newton_to_minimum = [&](const NewtonOptions& no, auto&& accept) {
    Eigen::VectorXd q = p.q;
    nr = newton_minimize(hessian_objective(p, nl), q, no);
    res.newton_iterations += nr.iterations;
    if (!(nr.converged && nr.is_minimum && accept())) return false;
    p.q = q;
    res.converged = true;
    res.message.clear();
    res.energy = nr.energy;
    res.max_force = nr.max_force;
    res.jammed = nr.energy >= e_unjammed;
    return true;
  };

  FireOptions fo = opt.fire;
  fo.energy_tol = e_unjammed;
  double handover = opt.handover;
  for (int attempt = 0; attempt < 6; ++attempt) {
    if (opt.use_newton) {
      // Hand over relative to the contact forces of the current state.
      fo.force_tol = std::max(opt.fire.force_tol, handover * mean_contact_force(p, nl));
    }
    const FireResult fr = fire_with_slides(gobj, p.q, inv_m, fo, hessian);
    res.fire_iterations += fr.iterations;
    res.energy = fr.energy;
    res.max_force = fr.max_force;
    res.jammed = fr.energy >= e_unjammed;
    if (!fr.converged) {
      res.message = "FIRE did not converge within " + std::to_string(fo.max_iterations) + " iterations";
      // FIRE can crawl for millions of steps along a very soft valley (low pressure, elongated
      // particles) short of the hand-over force; Newton from there may find the minimum it was
      // crawling towards. Kept only if it ends on a minimum, below the energy FIRE reached.
      // (Without the slow-iteration limit: from far away it may need many damped steps.)
      if (opt.use_newton && res.jammed) {
        NewtonOptions patient = opt.newton;
        patient.max_slow_iterations = 0;
        newton_to_minimum(patient, [&] { return nr.energy <= fr.energy && nr.energy >= e_unjammed; });
      }
      return res;
    }
    if (!res.jammed || !opt.use_newton) {
      res.converged = true;
      return res;
    }
    if (newton_to_minimum(opt.newton, [] { return true; })) return res;
    res.message = "Newton: " + (nr.is_minimum ? nr.message : std::string("ended off a minimum"));
    if (nr.is_minimum || !escape_saddle(p, nl, gobj)) handover *= 1e-3;
  }
  // Last resort: FIRE alone to the final tolerance (a state off a minimum, e.g. near a saddle of
  // a barely stable packing, is left by the dynamics, never by Newton).
  fo.force_tol = opt.fire.force_tol;
  const FireResult fr = fire_with_slides(gobj, p.q, inv_m, fo, hessian);
  res.fire_iterations += fr.iterations;
  res.energy = fr.energy;
  res.max_force = fr.max_force;
  res.jammed = fr.energy >= e_unjammed;
  res.converged = fr.converged;
  if (fr.converged) res.message.clear();
  return res;
}

RelaxResult relax_trust_region(Packing& p, const RelaxOptions& opt) {
  RelaxResult res;
  NeighbourList nl;
  TrustRegionOptions to;
  to.gradient_tol = opt.newton.force_tol;
  Eigen::VectorXd q = p.q;
  const TrustRegionResult tr = trust_region_minimize(dense_objective(p, nl), q, translation_gauge(p, p.n_dof()), to);
  p.q = q;
  res.converged = tr.converged;
  res.newton_iterations = tr.iterations;
  res.max_force = tr.max_gradient;
  res.energy = tr.value;
  res.jammed = tr.value >= opt.unjammed_energy_per_particle * p.N();
  if (!tr.converged) res.message = "trust region: " + tr.message;
  return res;
}

}  // namespace phigamma
