// Checks of the relaxed linear response against strain and compression steps, shared by the default
// and slow tests of src/mechanics/linear_response.cpp (issue 3, acceptance 1).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mechanics/linear_response.hpp"
#include "mechanics/rattlers.hpp"
#include "mechanics/strain_steps.hpp"
#include "support/jammed_packings.hpp"

namespace phigamma::test {

// Tolerances. MODEL.md 13 measured |G_LR - G_Sigma| / |G| = 1.8e-9 (Richardson-combined strain
// steps, 8 jammed states); acceptance 1 asks for 1e-6. Every first derivative of P or Sigma from
// steps is a central difference of the same kind as G_Sigma (same steps, same re-minimisation), so
// the same 1e-6 applies, but relative to the natural modulus scale of the field instead of the
// quantity itself, which may vanish by symmetry in an isotropic packing ((dP/dgamma)_phi,
// dSigma/dln lambda): the scale is G_affine for shear and |d2U_affine(1,1)| / A for scaling.
// dU/dmu (relaxed = affine at force balance, MODEL.md 8) is a central difference of U: round-off
// eps U / delta ~ 1e-16 U / delta, tiny against 1e-6 A P. The second difference of U (not part of
// the acceptance; checked as a consistency test) is ill-conditioned: besides eps U / (A delta^2)
// (MODEL.md 8: G_U to 1.6e-7 at delta = 1e-4), each re-minimised state carries an energy error
// ~ |g| |dq| with |g| ~ 1e-15 and |dq| ~ |g| / lambda_min, and at P = 1e-6 the network margin forces
// delta down to ~2e-9 while quartic modes give lambda_min ~ 3e-7: (1e-15 * 3e-9) / (4e-18 A) ~ 1e-6
// of the modulus, observed up to 1.6e-5 (N = 16, R = 1.5). Hence 1e-4 of the scale for it.
constexpr double kTolFirst = 1e-6;
constexpr double kTolU = 1e-6;
constexpr double kTolSecond = 1e-4;

struct ResponseTally {
  int valid = 0, invalid = 0;
};

/// Shear: G, (dP/dgamma)_phi, dU/dgamma and d2U*/dgamma2 against step_derivatives(field_shear).
/// Returns whether the steps were valid (network unchanged, relaxations converged).
inline bool check_shear_response(const Packing& p, const std::string& label) {
  const auto terms = active_terms_of(p);
  const FloppyParticles f = find_floppy_particles(p, terms);
  const LinearResponse lr = linear_response(p, terms, f);
  const StepDerivatives sd = step_derivatives(p, field_shear);
  const double G = lr.G();
  const double scale = std::abs(lr.G_affine());
  // MODEL.md 8: Xi has no weight on the dropped modes (observed <~ 1e-14).
  EXPECT_LT(lr.xi_on_dropped, 1e-10 * std::abs(lr.d2U_affine(0, 0)));
  EXPECT_GT(lr.min_eigenvalue, 0.0);
  if (!sd.valid) {
    std::printf("[ measured ] shear %s: INVALID steps (%s), delta %.2e, G %.4e\n", label.c_str(),
                sd.message.c_str(), sd.delta, G);
    EXPECT_FALSE(sd.message.empty());
    EXPECT_TRUE(std::isnan(sd.dSigma));  // never a silent number
    return false;
  }
  const double eG = std::abs(G - sd.dSigma) / std::abs(G);
  const double eP = std::abs(lr.dP_dgamma_phi() - sd.dP) / scale;
  const double eU = std::abs(lr.dU_dgamma_phi() - sd.dU) / (lr.area * lr.pressure());
  const double e2 = std::abs(lr.d2U_relaxed(0, 0) - sd.d2U) / (lr.area * scale);
  std::printf("[ measured ] shear %s: delta %.2e G %.6e G_num %.6e rel %.1e | dP/dgamma %.3e rel %.1e "
              "| dU %.1e | d2U %.1e | residual %.1e\n",
              label.c_str(), sd.delta, G, sd.dSigma, eG, lr.dP_dgamma_phi(), eP, eU, e2,
              sd.max_residual);
  EXPECT_LT(eG, kTolFirst) << "G = " << G << ", G_numeric = " << sd.dSigma;
  EXPECT_LT(eP, kTolFirst);
  EXPECT_LT(eU, kTolU);
  EXPECT_LT(e2, kTolSecond);
  EXPECT_GT(sd.delta, 0.0);
  EXPECT_LE(sd.delta, StepOptions{}.delta);
  return true;
}

/// Compression: dP/dln lambda, dSigma/dln lambda, dU/dln lambda and d2U*/dln lambda^2 against
/// step_derivatives(field_scaling).
inline bool check_scaling_response(const Packing& p, const std::string& label) {
  const auto terms = active_terms_of(p);
  const FloppyParticles f = find_floppy_particles(p, terms);
  const LinearResponse lr = linear_response(p, terms, f);
  const StepDerivatives sd = step_derivatives(p, field_scaling);
  const double scale = std::abs(lr.d2U_affine(1, 1)) / lr.area;
  const double dP = lr.dP_dlnlambda_gamma();
  const double dSigma = lr.d2U_relaxed(0, 1) / lr.area - 2 * lr.shear_stress();
  if (!sd.valid) {
    std::printf("[ measured ] scaling %s: INVALID steps (%s), delta %.2e\n", label.c_str(),
                sd.message.c_str(), sd.delta);
    EXPECT_FALSE(sd.message.empty());
    EXPECT_TRUE(std::isnan(sd.dP));
    return false;
  }
  const double eP = std::abs(dP - sd.dP) / std::abs(dP);
  const double eS = std::abs(dSigma - sd.dSigma) / scale;
  const double eU = std::abs(lr.dU[1] - sd.dU) / (lr.area * lr.pressure());
  const double e2 = std::abs(lr.d2U_relaxed(1, 1) - sd.d2U) / (lr.area * scale);
  std::printf("[ measured ] scaling %s: delta %.2e dP/dlnl %.6e num %.6e rel %.1e | dSigma/dlnl %.3e "
              "rel %.1e | dU %.1e | d2U %.1e\n",
              label.c_str(), sd.delta, dP, sd.dP, eP, dSigma, eS, eU, e2);
  EXPECT_LT(eP, kTolFirst);
  EXPECT_LT(eS, kTolFirst);
  EXPECT_LT(eU, kTolU);
  EXPECT_LT(e2, kTolSecond);
  // Compression raises the pressure: B > 0 (dP/dln lambda < 0).
  EXPECT_LT(dP, 0.0);
  EXPECT_GT(lr.bulk_modulus(), 0.0);
  return true;
}

/// Runs both checks over `seeds` converged packings (seeds 1, 2, ...; a seed whose compression
/// fails is reported and replaced by the next, at most three times: compression itself is tested in
/// tests/protocols). The invalid steps must stay a minority.
inline void check_responses(int N, double R, double P, int seeds) {
  int valid_shear = 0, valid_scaling = 0, n = 0, failed = 0;
  for (int s = 1; n < seeds && failed <= 3; ++s) {
    const CompressionResult& c = jammed(N, R, P, s);
    const std::string label = case_label(N, R, P) + "_seed" + std::to_string(s);
    if (!c.converged) {
      std::printf("[ measured ] %s: compression failed (%s), seed skipped\n", label.c_str(),
                  c.message.c_str());
      ++failed;
      continue;
    }
    SCOPED_TRACE(label);
    ++n;
    valid_shear += check_shear_response(c.packing, label);
    valid_scaling += check_scaling_response(c.packing, label);
  }
  std::printf("[ measured ] %s: valid shear steps %d/%d, valid scaling steps %d/%d, compression "
              "failures %d\n",
              case_label(N, R, P).c_str(), valid_shear, n, valid_scaling, n, failed);
  ASSERT_EQ(n, seeds);
  EXPECT_GT(2 * valid_shear, n);
  EXPECT_GT(2 * valid_scaling, n);
}

}  // namespace phigamma::test
