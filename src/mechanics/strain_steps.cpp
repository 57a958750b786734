// Finite-step relaxed derivatives with Newton re-minimisation.
#include "mechanics/strain_steps.hpp"

#include <cmath>

#include "mechanics/linear_response.hpp"
#include "mechanics/network_margin.hpp"
#include "mechanics/rattlers.hpp"
#include "minimize/packing_objective.hpp"
#include "minimize/relax.hpp"
#include "model/contact_network.hpp"
#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "model/stress.hpp"

namespace phigamma {
namespace {

struct Observed {
  double U = 0, P = 0, Sigma = 0, residual = 0;
  Network network;
  bool converged = false;
};

Observed observe(const Packing& p, const FloppyParticles& floppy) {
  Observed o;
  const auto all = active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), false);
  const auto terms = backbone_terms(all, floppy);
  o.U = energy(terms);
  o.P = pressure(terms, p.box);
  o.Sigma = shear_stress(terms, p.box);
  o.residual = gradient(terms, p.n_dof()).cwiseAbs().maxCoeff();
  o.network = network_of(terms);
  return o;
}

Observed stepped(const Packing& base, const FloppyParticles& floppy,
                 const Eigen::VectorXd& nonaffine_velocity, int field, double h,
                 const NewtonOptions& nopt) {
  Packing p = base;
  // Start Newton from the linear-response prediction (affine map plus h times the non-affine
  // velocity): from the bare affine state a contact with an overlap ~P can open transiently and
  // Newton would then relax into another network. The converged state does not depend on it.
  p.q += h * nonaffine_velocity;
  if (field == field_shear) {
    apply_shear(p, h);
  } else {
    apply_scaling(p, std::exp(h));
  }
  NeighbourList nl;
  const NewtonResult nr = newton_minimize(hessian_objective(p, nl), p.q, nopt);
  Observed o = observe(p, floppy);
  o.converged = nr.converged && nr.is_minimum;
  return o;
}

}  // namespace

StepDerivatives step_derivatives(const Packing& relaxed, int field, const StepOptions& opt) {
  StepDerivatives out;
  constexpr double skin = 0.25;  // watch pairs within this gap for the network margin
  const auto pairs = find_pair_images(relaxed, skin, PairSearch::automatic);
  const auto terms = active_terms(relaxed, pairs, true);
  const FloppyParticles floppy = find_floppy_particles(relaxed, terms);
  const LinearResponse lr = linear_response(relaxed, terms, floppy);
  const double margin =
      network_margin(relaxed, candidate_terms(relaxed, pairs, false, skin), floppy, lr, field);
  const Observed o0 = observe(relaxed, floppy);
  const Eigen::VectorXd& v = lr.nonaffine_velocity[field];
  // The first-order margin can overestimate the room where the packing is nearly unstable:
  // shrink the step until the network survives all four steps.
  double delta = std::min(opt.delta, opt.margin_fraction * margin);
  for (int attempt = 0; attempt < opt.attempts; ++attempt, delta *= 0.25) {
    out = StepDerivatives{};
    out.delta = delta;
    out.max_residual = o0.residual;
    out.network_unchanged = true;
    bool converged = true;
    double D[2][3];  // [delta, 2 delta][U, P, Sigma] central differences
    double D2[2];
    for (int k = 0; k < 2; ++k) {
      const double h = delta * (k + 1);
      const Observed op = stepped(relaxed, floppy, v, field, h, opt.newton);
      const Observed om = stepped(relaxed, floppy, v, field, -h, opt.newton);
      converged = converged && op.converged && om.converged;
      out.network_unchanged =
          out.network_unchanged && op.network == o0.network && om.network == o0.network;
      out.max_residual = std::max({out.max_residual, op.residual, om.residual});
      D[k][0] = (op.U - om.U) / (2 * h);
      D[k][1] = (op.P - om.P) / (2 * h);
      D[k][2] = (op.Sigma - om.Sigma) / (2 * h);
      D2[k] = (op.U + om.U - 2 * o0.U) / (h * h);
    }
    auto rich = [](double d1, double d2) { return (4 * d1 - d2) / 3; };
    out.dU = rich(D[0][0], D[1][0]);
    out.dP = rich(D[0][1], D[1][1]);
    out.dSigma = rich(D[0][2], D[1][2]);
    out.d2U = rich(D2[0], D2[1]);
    out.valid = converged && out.network_unchanged;
    if (out.valid) return out;
    out.message = !converged ? "re-minimisation after a step did not converge"
                             : "the contact network changed within the step";
  }
  out.dU = out.dP = out.dSigma = out.d2U = std::nan("");
  return out;
}

}  // namespace phigamma
