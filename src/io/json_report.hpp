// JSON forms of the reports printed by `phigamma eval` and `phigamma modulus` (FORMATS.md).
#pragma once

#include <nlohmann/json.hpp>

#include "mechanics/modulus_report.hpp"
#include "mechanics/state_summary.hpp"

namespace phigamma {

/// FORMATS.md `eval`: N, shape, phi, gamma, U, P, Sigma, stress{xx,xy,yy}, max_force, max_torque,
/// contacts{total,end_end,end_middle,middle_middle} (+ "constraints", an addition), rattlers,
/// crossed_segments (+ "sliders").
nlohmann::ordered_json to_json(const StateSummary& s);

/// FORMATS.md `modulus`: G, G_numeric (null if the network changed within the steps), G_affine,
/// G_nonaffine, B, P, contacts, rattlers, sliders, quartic_modes, isostatic_expected, isostatic;
/// additions: G_affine_appendix, G_numeric_step, Sigma, min_eigenvalue, max_residual, note.
nlohmann::ordered_json to_json(const ModulusReport& r, double step);

}  // namespace phigamma
