// The affine shear modulus from the seed paper's Appendix A formulas, as corrected in MODEL.md 12.
#pragma once

#include <vector>

#include "geometry/box.hpp"
#include "model/terms.hpp"

namespace phigamma {

/// Per-term d2U/dgamma2 along the affine shear path written with the paper's r' and r'' in terms
/// of f1..f4 (end-end) and the end-middle corrections (projection lambda_i = (c_ij + lambda_j u_j) .
/// u_i, r'' minus (lambda_i')^2 / r). An independent route to G_affine for cross-checks.
double appendix_d2U_dgamma2(const Term& t);

/// G_affine = L^-2 sum over terms of appendix_d2U_dgamma2 (paper Eq. A4).
double appendix_affine_modulus(const std::vector<Term>& terms, const Box& box);

}  // namespace phigamma
