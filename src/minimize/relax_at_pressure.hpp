// Relaxation at fixed pressure and strain: FIRE on the enthalpy U + P_t A with the box size as a
// degree of freedom, then Newton polish (used to restore the pressure after jump changes).
#pragma once

#include "minimize/relax.hpp"
#include "minimize/trust_region.hpp"
#include "model/packing.hpp"

namespace phigamma {

/// Minimise H = U + P_t A over the coordinates and ln L at fixed gamma (particles move affinely
/// with the box plus their own displacements). Unlike relax-then-compress, this never passes
/// through unjammed states, where FIRE slows down critically. The result is a mechanically stable
/// state with P = P_t up to the FIRE tolerance (max |dH/dx| < 1e-7 P_t); callers polish
/// it with a Newton corrector (FrozenNetwork::correct). Updates p.
RelaxResult relax_at_pressure(Packing& p, double P_target, const RelaxOptions& opt = {});

/// The enthalpy H = U + P_t A of packings made from `ref` in the coordinates x = (q in units of
/// ref's box, s = ln(L / L_ref)) at ref's strain, with its gradient and exact Hessian (dense),
/// the objective of relax_at_pressure_trust_region; +inf where segments cross. x = (ref.q, 0) is ref.
DenseObjective enthalpy_objective(const Packing& ref, double P_target);

/// The same minimisation by trust-region Newton on the enthalpy (exact Hessian in (x, s), dense),
/// as relax_trust_region at the fixed box: for the states FIRE does not finish (N = 6, R = 2 at
/// P_t = 1e-7: a valley of curvature ~1e-13 against ~30 for the contacts, followed for ~4000
/// iterations). Converged: max |dH/dx| < max(opt.fire.force_tol, 1e-7 P_t) with no negative
/// curvature. Updates p.
RelaxResult relax_at_pressure_trust_region(Packing& p, double P_target, const RelaxOptions& opt = {});

}  // namespace phigamma
