// Stencil evaluation of the stress-dilatancy decomposition.
#include "continuation/stress_dilatancy.hpp"

namespace phigamma {

namespace {

/// One second-order stencil evaluation with steps (h, d).
DilatancyTerms stencil(const Packing& sample, const FrozenNetwork& fam, double h, double d) {
  DilatancyTerms out;
  const FrozenEvaluation e0 = fam.evaluate(sample);
  const double P0 = e0.P;
  if (!(P0 > 0)) return out;
  const Tangent t0 = fam.tangent(sample, PathKind::pressure, e0);
  double phi[3][3], U[3][3];
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      Packing s = sample;
      FrozenNetwork::predict(s, PathKind::pressure, t0, i * h);
      const CorrectorResult c = fam.correct(s, PathKind::pressure, P0 * (1 + j * d));
      if (!c.converged) return out;
      phi[i + 1][j + 1] = packing_fraction(s);
      U[i + 1][j + 1] = fam.evaluate(s).U;
    }
  }
  const double dP = P0 * d;
  auto derivs = [&](double f[3][3], double& f_g, double& f_gg, double& f_P, double& f_gP) {
    f_g = (f[2][1] - f[0][1]) / (2 * h);
    f_gg = (f[2][1] - 2 * f[1][1] + f[0][1]) / (h * h);
    f_P = (f[1][2] - f[1][0]) / (2 * dP);
    f_gP = (f[2][2] - f[2][0] - f[0][2] + f[0][0]) / (4 * h * dP);
  };
  double phi_g, phi_gg, phi_P, phi_gP, U_g, U_gg, U_P, U_gP;
  derivs(phi, phi_g, phi_gg, phi_P, phi_gP);
  derivs(U, U_g, U_gg, U_P, U_gP);
  const double A = sample.box.area(), phi0 = phi[1][1];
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

}  // namespace

DilatancyTerms stress_dilatancy_terms(const Packing& sample, const FrozenNetwork& fam, double h,
                                      double d) {
  // Richardson: every derivative has even error terms in (h, d), so (4 f(h,d) - f(2h,2d)) / 3
  // cancels the O(h^2, d^2) part.
  const DilatancyTerms a = stencil(sample, fam, h, d), b = stencil(sample, fam, 2 * h, 2 * d);
  if (!a.valid || !b.valid) return a.valid ? a : b;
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

}  // namespace phigamma
