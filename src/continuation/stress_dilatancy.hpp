// The three-term decomposition G = G1 + G2 + G3 of the stress-dilatancy relation (paper Eqs. 5-7),
// computed from the family's own fixed-pressure curves phi_P(gamma) and U_P(gamma).
#pragma once

#include "continuation/frozen_network.hpp"
#include "model/packing.hpp"

namespace phigamma {

/// Paper Eq. (7), MODEL.md section 10:
///   G1 = (1/A) [d (dU/dgamma)_P / dgamma]_phi,  G2 = -(P/phi) [d (dphi/dgamma)_P / dgamma]_phi,
///   G3 = -(1/phi) (dP/dgamma)_phi (dphi/dgamma)_P,
/// where [dX/dgamma]_phi = (dX/dgamma)_P + (dX/dP)_gamma (dP/dgamma)_phi and
/// (dP/dgamma)_phi = -(dphi/dgamma)_P / (dphi/dP)_gamma.
/// Scheme: phi and U of the frozen family are solved (Newton, to round-off) on the 3 x 3 stencils
/// gamma + {-h, 0, h} x P (1 + {-d, 0, d}) and the same with (2h, 2d); central differences,
/// Richardson-combined, give every derivative with truncation error O(h^4, d^4) and round-off
/// ~eps/h^2 in phi. Without Richardson the O(h^2) error is ~(h / family scale)^2, about 1e-5 at
/// h = 1e-4 for N = 6 disk families; with it the sum matches G(Hessian) to ~1e-7 (tests).
/// Adaptive: where the two stencils of the Richardson pair differ by more than 1e-5 of the terms
/// (next to a fold the family bends on scales below h), h is divided by 4 (and d by 2) up to five times and
/// the best-agreeing pair is kept; where no central stencil has a state (a family end whose
/// frozen continuation folds just past it), second-order one-sided stencils
/// gamma + side * {0, h, 2h, 3h} are used instead (tests: <= 1e-4 for N = 16 at such samples).
struct DilatancyTerms {
  bool valid = false;
  double G1 = 0, G2 = 0, G3 = 0;
  double dphi_dgamma_P = 0;    ///< (dphi/dgamma)_P
  double d2phi_dgamma2_P = 0;  ///< curvature of phi_P(gamma): > 0 upward, < 0 downward
  double dP_dgamma_phi = 0;
  double dU_dgamma_P = 0;
};

DilatancyTerms stress_dilatancy_terms(const Packing& sample, const FrozenNetwork& family,
                                      double h_gamma = 3e-5, double rel_dP = 1e-3);

}  // namespace phigamma
