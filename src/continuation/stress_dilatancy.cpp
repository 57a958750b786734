// Stencil evaluation of the stress-dilatancy decomposition.
#include "continuation/stress_dilatancy.hpp"

#include <algorithm>
#include <array>
#include <vector>
#include <cmath>
#include <limits>

namespace phigamma {

namespace {

/// One second-order stencil evaluation with steps (h, d). side = 0: central in gamma
/// (gamma + {-h, 0, h}); side = +1 or -1: one-sided (gamma + side * {0, h, 2h, 3h}), for samples at
/// the end of a family whose frozen continuation folds just past it.
DilatancyTerms stencil(const Packing& sample, const FrozenNetwork& fam, double h, double d, int side) {
  DilatancyTerms out;
  const FrozenEvaluation e0 = fam.evaluate(sample);
  const double P0 = e0.P;
  if (!(P0 > 0)) return out;
  const Tangent t0 = fam.tangent(sample, PathKind::pressure, e0);
  // Offsets in units of h: central {-1, 0, 1}, one-sided {0, 1, 2, 3} * side.
  const std::vector<int> offsets = side == 0 ? std::vector<int>{-1, 0, 1} : std::vector<int>{0, side, 2 * side, 3 * side};
  const int m = static_cast<int>(offsets.size());
  std::vector<std::array<double, 3>> phi(m), U(m);
  for (int i = 0; i < m; ++i) {
    for (int j = -1; j <= 1; ++j) {
      Packing s = sample;
      FrozenNetwork::predict(s, PathKind::pressure, t0, offsets[i] * h);
      const CorrectorResult c = fam.correct(s, PathKind::pressure, P0 * (1 + j * d));
      if (!c.converged) return out;
      phi[i][j + 1] = packing_fraction(s);
      U[i][j + 1] = fam.evaluate(s).U;
    }
  }
  const double dP = P0 * d;
  // d/dgamma and d2/dgamma2 at offset 0 from the values at the offsets (second order either way).
  auto d1 = [&](auto&& f) {
    return side == 0 ? (f(2) - f(0)) / (2 * h) : side * (-3 * f(0) + 4 * f(1) - f(2)) / (2 * h);
  };
  auto d2 = [&](auto&& f) {
    return side == 0 ? (f(2) - 2 * f(1) + f(0)) / (h * h) : (2 * f(0) - 5 * f(1) + 4 * f(2) - f(3)) / (h * h);
  };
  const int c0 = side == 0 ? 1 : 0;  // index of offset 0
  auto derivs = [&](const std::vector<std::array<double, 3>>& f, double& f_g, double& f_gg, double& f_P, double& f_gP) {
    f_g = d1([&](int i) { return f[i][1]; });
    f_gg = d2([&](int i) { return f[i][1]; });
    f_P = (f[c0][2] - f[c0][0]) / (2 * dP);
    f_gP = d1([&](int i) { return (f[i][2] - f[i][0]) / (2 * dP); });
  };
  double phi_g, phi_gg, phi_P, phi_gP, U_g, U_gg, U_P, U_gP;
  derivs(phi, phi_g, phi_gg, phi_P, phi_gP);
  derivs(U, U_g, U_gg, U_P, U_gP);
  const double A = sample.box.area(), phi0 = phi[c0][1];
  out.dphi_dgamma_P = phi_g;
  out.d2phi_dgamma2_P = phi_gg;
  out.dU_dgamma_P = U_g;
  out.dP_dgamma_phi = -phi_g / phi_P;
  out.G1 = (U_gg + U_gP * out.dP_dgamma_phi) / A;
  out.G2 = -(P0 / phi0) * (phi_gg + phi_gP * out.dP_dgamma_phi);
  out.G3 = -(1.0 / phi0) * out.dP_dgamma_phi * phi_g;
  out.valid = true;
  return out;
}

/// Richardson combination of the stencils (h, d) and (2h, 2d): every derivative has even error
/// terms, so (4 f(h, d) - f(2h, 2d)) / 3 cancels the O(h^2, d^2) part. `spread` receives the
/// largest difference of G1, G2, G3 between the two, over the largest of them: an estimate of the
/// O(h^2) error, whose square bounds what is left after the combination.
DilatancyTerms richardson(const Packing& sample, const FrozenNetwork& fam, double h, double d, int side,
                          double& spread) {
  const DilatancyTerms a = stencil(sample, fam, h, d, side), b = stencil(sample, fam, 2 * h, 2 * d, side);
  spread = std::numeric_limits<double>::infinity();
  if (!a.valid || !b.valid) return DilatancyTerms{};
  const double scale = std::max({std::abs(a.G1), std::abs(a.G2), std::abs(a.G3)});
  spread = std::max({std::abs(a.G1 - b.G1), std::abs(a.G2 - b.G2), std::abs(a.G3 - b.G3)}) / scale;
  auto r = [](double x, double y) { return (4 * x - y) / 3; };
  DilatancyTerms out = a;
  out.G1 = r(a.G1, b.G1);
  out.G2 = r(a.G2, b.G2);
  out.G3 = r(a.G3, b.G3);
  out.dphi_dgamma_P = r(a.dphi_dgamma_P, b.dphi_dgamma_P);
  out.d2phi_dgamma2_P = r(a.d2phi_dgamma2_P, b.d2phi_dgamma2_P);
  out.dP_dgamma_phi = r(a.dP_dgamma_phi, b.dP_dgamma_phi);
  out.dU_dgamma_P = r(a.dU_dgamma_P, b.dU_dgamma_P);
  return out;
}

}  // namespace

DilatancyTerms stress_dilatancy_terms(const Packing& sample, const FrozenNetwork& fam, double h,
                                      double d) {
  // Near a fold of phi_P(gamma) (or a sharp bend of the family) the curve changes on scales
  // below h. There the stencil is refined, h / 4 and d / 2 each time (next to a fold in gamma the
  // family may not exist at P (1 +- d) either), until the two stencils of the Richardson pair agree
  // to 1e-5 of the terms; the last refinement that still cut their disagreement is kept (below
  // that, round-off ~eps/h^2 takes over). If no central stencil fits (a sample at the end of a
  // family whose frozen continuation folds right past it), one-sided stencils on either side are
  // tried the same way.
  DilatancyTerms best;
  double best_spread = std::numeric_limits<double>::infinity();
  for (int side : {0, -1, 1}) {
    double hk = h, dk = d;
    for (int k = 0; k < 6 && !(best_spread < 1e-5); ++k, hk /= 4, dk /= 2) {
      double spread = 0;
      const DilatancyTerms t = richardson(sample, fam, hk, dk, side, spread);
      // A refinement counts only if it cuts the spread by 4 or more: where truncation dominates
      // the spread falls as h^2 (16x per step), where round-off does it does not fall.
      if (t.valid && spread < 0.25 * best_spread) {
        best = t;
        best_spread = spread;
      }
    }
    if (best.valid) break;
  }
  return best;
}

}  // namespace phigamma
