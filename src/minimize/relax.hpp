// Relaxation at fixed box: FIRE to a near-minimum, then Newton to round-off force balance.
#pragma once

#include <string>

#include "minimize/fire.hpp"
#include "minimize/newton.hpp"
#include "model/packing.hpp"

namespace phigamma {

struct RelaxOptions {
  FireOptions fire;      ///< fire.force_tol is the final tolerance when Newton is not used
  NewtonOptions newton;
  bool use_newton = true;
  /// FIRE hands over to Newton once max |force| < handover * (mean contact force |V'|): by then
  /// the contact network is settled and Newton converges quadratically. If Newton ends off a
  /// minimum (a saddle whose negative curvature, ~P, FIRE would leave only very slowly), the
  /// state is stepped along the most negative Hessian eigenvector and FIRE resumes; if Newton
  /// stagnates, FIRE resumes with a 1e-3 tighter hand-over. Six attempts, then FIRE alone.
  double handover = 1e-4;
  /// Unjammed: stop when U/N < unjammed_energy_per_particle [epsilon] (MODEL.md / issue 2: at
  /// U/N < 1e-20 the overlaps are ~1e-10 and P ~ 1e-10, far below any target pressure).
  double unjammed_energy_per_particle = 1e-20;
  /// Between FIRE chunks that did not converge, slide along the soft modes first (dense Hessian,
  /// up to kSoftSlideDofLimit dofs; src/minimize/slides.hpp), else along the force only.
  bool soft_mode_slides = true;
};

struct RelaxResult {
  bool converged = false;
  bool jammed = false;     ///< U/N above the unjammed threshold at the end
  long fire_iterations = 0;
  int newton_iterations = 0;
  double energy = 0;
  double max_force = 0;    ///< final max |dU/dq| component (forces and torques)
  std::string message;
};

/// Relax p in place at its box. Never throws on non-convergence: see the result.
RelaxResult relax(Packing& p, const RelaxOptions& opt = {});

/// The same minimisation by trust-region Newton (src/minimize/trust_region.hpp, dense exact
/// Hessian), for states where FIRE crawls for millions of steps past a saddle or along a nearly
/// flat valley: it follows the negative curvature and converges in tens to thousands of cheap
/// iterations. Converged: max |dU/dq| < opt.newton.force_tol with no negative curvature. Not the
/// paper's dynamics, so it may end in another minimum than FIRE would; the continuation engine
/// uses it only where FIRE has failed. Updates p.
RelaxResult relax_trust_region(Packing& p, const RelaxOptions& opt = {});

}  // namespace phigamma
