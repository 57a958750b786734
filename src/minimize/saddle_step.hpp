// Leaving a saddle along its unstable mode (a unit vector; steps a of either sign along it): the
// steps shared by the relaxations and the continuation engine.
#pragma once

#include <functional>

#include "model/packing.hpp"

namespace phigamma {

/// Of +-1e-4, 1e-3, 1e-2, 1e-1, the step with the lowest objective(a), if that is below
/// objective(0); NaN if none is.
double lowering_step(const std::function<double(double)>& objective);

/// Where a pair out of contact closes along the mode within 1e-2 on either side: 1.5 times the
/// distance to the nearest such closing, on the + side unless the - side's is nearer by more than
/// 1e-6 relative (from the gaps in moved(a), the packing moved by a, at a probe of 1e-8); NaN if
/// no pair closes. The pair blocks the mode within a fraction of its gap, where the mode lowers
/// the energy by less than FIRE's tolerance or lowering_step resolves (N = 6 disks at P = 1e-7:
/// gaps of 1e-7 .. 4e-7, gains of 1e-20 .. 1e-19 in an enthalpy of 1e-6); a relaxation from
/// there ends on the state that the pair holds.
double blocking_pair_step(const std::function<Packing(double)>& moved);

/// lowering_step, else blocking_pair_step (the relaxation at fixed pressure and the engine's
/// jump relaxations; relax() at the fixed box uses lowering_step alone).
double saddle_step(const std::function<double(double)>& objective, const std::function<Packing(double)>& moved);

}  // namespace phigamma
