// First-order distance (in a deformation parameter) to the next change of the contact network.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "mechanics/linear_response.hpp"
#include "mechanics/rattlers.hpp"
#include "model/packing.hpp"
#include "model/terms.hpp"

namespace phigamma {

/// Rate of change of zeta of a term when q moves with velocity v (global) on top of the affine
/// field `field` (field < 0: no affine part).
Vec4 local_velocity(const Term& t, const Eigen::VectorXd& v, int field);

/// Gradient of the unclamped projection s* = w . u_A in zeta.
Vec4 projection_gradient(const Term& t);

/// The smallest |Delta mu| at which, to first order along the relaxed path of field mu (affine
/// motion plus the non-affine velocity of lr), an active term opens (r -> sigma), a candidate
/// term closes, or an active term changes type (|s*| -> l_A). `candidates` are all terms of the
/// candidate pair images (candidate_terms()); terms touching a rattler are ignored. Returns +inf
/// if nothing moves.
double network_margin(const Packing& p, const std::vector<Term>& candidates, const FloppyParticles& f,
                      const LinearResponse& lr, int field);

}  // namespace phigamma
