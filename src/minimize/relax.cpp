// FIRE + Newton relaxation of a packing.
#include "minimize/relax.hpp"

#include <cmath>

#include "minimize/packing_objective.hpp"
#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "model/terms.hpp"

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

RelaxResult relax(Packing& p, const RelaxOptions& opt) {
  RelaxResult res;
  NeighbourList nl;
  const auto gobj = gradient_objective(p, nl);
  const Eigen::VectorXd inv_m = inverse_masses(p);
  const double e_unjammed = opt.unjammed_energy_per_particle * p.N();

  FireOptions fo = opt.fire;
  fo.energy_tol = e_unjammed;
  double handover = opt.handover;
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (opt.use_newton) {
      // Hand over relative to the contact forces of the current state.
      fo.force_tol = std::max(opt.fire.force_tol, handover * mean_contact_force(p, nl));
    }
    const FireResult fr = fire_minimize(gobj, p.q, inv_m, fo);
    res.fire_iterations += fr.iterations;
    res.energy = fr.energy;
    res.max_force = fr.max_force;
    res.jammed = fr.energy >= e_unjammed;
    if (!fr.converged) {
      res.message = "FIRE did not converge within " + std::to_string(fo.max_iterations) + " iterations";
      return res;
    }
    if (!res.jammed || !opt.use_newton) {
      res.converged = true;
      return res;
    }
    Eigen::VectorXd q = p.q;
    const NewtonResult nr = newton_minimize(hessian_objective(p, nl), q, opt.newton);
    res.newton_iterations += nr.iterations;
    if (nr.converged && nr.is_minimum) {
      p.q = q;
      res.converged = true;
      res.message.clear();
      res.energy = nr.energy;
      res.max_force = nr.max_force;
      res.jammed = nr.energy >= e_unjammed;
      return res;
    }
    res.message = "Newton: " + (nr.is_minimum ? nr.message : std::string("ended off a minimum"));
    handover *= 1e-3;
  }
  return res;
}

}  // namespace phigamma
