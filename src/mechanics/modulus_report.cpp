// The modulus report: three routes to G plus counting.
#include "mechanics/modulus_report.hpp"

#include <algorithm>
#include <cmath>

#include "mechanics/appendix_modulus.hpp"
#include "mechanics/linear_response.hpp"
#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "model/stress.hpp"

namespace phigamma {

ModulusReport modulus_report(const Packing& p, const StepOptions& steps) {
  ModulusReport r;
  const auto terms = active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), true);
  const FloppyParticles floppy = find_floppy_particles(p, terms);
  const LinearResponse lr = linear_response(p, terms, floppy);
  r.G = lr.G();
  r.G_affine = lr.G_affine();
  r.G_nonaffine = lr.G_nonaffine();
  r.G_affine_appendix = appendix_affine_modulus(backbone_terms(terms, floppy), p.box);
  r.B = lr.bulk_modulus();
  r.dP_dgamma = lr.dP_dgamma_phi();
  r.P = pressure(terms, p.box);
  r.Sigma = shear_stress(terms, p.box);
  for (const Term& t : terms) {
    r.max_contact_force = std::max(r.max_contact_force, std::abs(t.dV));
    if (floppy.rattler[t.key.A] || floppy.rattler[t.key.B]) r.rattler_force = std::max(r.rattler_force, std::abs(t.dV));
  }
  r.min_eigenvalue = lr.min_eigenvalue;
  r.max_residual = terms.empty() ? 0.0 : gradient(terms, p.n_dof()).cwiseAbs().maxCoeff();
  const StepDerivatives sd = step_derivatives(p, field_shear, steps);
  r.numeric_valid = sd.valid;
  r.numeric_message = sd.message;
  r.G_numeric = sd.dSigma;
  r.numeric_step = sd.delta;
  r.count = isostatic_count(p, terms, floppy);
  return r;
}

}  // namespace phigamma
