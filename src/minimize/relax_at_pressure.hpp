// Relaxation at fixed pressure and strain: FIRE on the enthalpy U + P_t A with the box size as a
// degree of freedom, then Newton polish (used to restore the pressure after jump changes).
#pragma once

#include "minimize/relax.hpp"
#include "model/packing.hpp"

namespace phigamma {

/// Minimise H = U + P_t A over the coordinates and ln L at fixed gamma (particles move affinely
/// with the box plus their own displacements). Unlike relax-then-compress, this never passes
/// through unjammed states, where FIRE slows down critically. The result is a mechanically stable
/// state with P = P_t up to the FIRE tolerance (max |dH/dx| < 1e-7 P_t); callers polish
/// it with a Newton corrector (FrozenNetwork::correct). Updates p.
RelaxResult relax_at_pressure(Packing& p, double P_target, const RelaxOptions& opt = {});

}  // namespace phigamma
