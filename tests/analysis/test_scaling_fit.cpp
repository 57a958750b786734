// Issue 6, acceptance 2: the fit of <G> = G0 + b P^chi / (1 + c P^(chi - beta)) (and of its c = 0
// form) recovers the parameters of synthetic data generated with the form: exactly (to 1e-6) without
// noise, and within 4 reported standard errors with 1e-3 relative Gaussian noise.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "analysis/scaling_fit.hpp"

namespace phigamma {
namespace {

struct Truth {
  double G0, b, chi, c, beta;
};

// The paper's range: 1e-7 <= P <= 1e-2, log-spaced.
std::vector<double> pressures(int n) {
  std::vector<double> P(n);
  for (int i = 0; i < n; ++i) P[i] = std::pow(10.0, -7.0 + 5.0 * i / (n - 1));
  return P;
}

std::vector<double> synthetic(const std::vector<double>& P, const Truth& t, double noise, unsigned long seed) {
  gsl_rng* r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, seed);
  std::vector<double> G(P.size());
  for (size_t i = 0; i < P.size(); ++i) {
    G[i] = scaling_form(P[i], t.G0, t.b, t.chi, t.c, t.beta) * (1 + noise * gsl_ran_gaussian(r, 1.0));
  }
  gsl_rng_free(r);
  return G;
}

// Crossover at P* = c^(-1 / (chi - beta)) = 1e-5, inside the data (chi 0.9, beta 0.5: R = 1.5-like).
const Truth kCrossover{2e-3, 3.0, 0.9, 100.0, 0.5};

TEST(ScalingFit, RecoversTheCrossoverFormExactly) {
  const std::vector<double> P = pressures(30);
  const ScalingFit f = fit_scaling(P, synthetic(P, kCrossover, 0.0, 1), true);
  ASSERT_TRUE(f.valid) << f.message;
  EXPECT_NEAR(f.G0, kCrossover.G0, 1e-6 * kCrossover.G0);
  EXPECT_NEAR(f.b, kCrossover.b, 1e-6 * kCrossover.b);
  EXPECT_NEAR(f.chi, kCrossover.chi, 1e-6);
  EXPECT_NEAR(f.c, kCrossover.c, 1e-6 * kCrossover.c);
  EXPECT_NEAR(f.beta, kCrossover.beta, 1e-6);
  EXPECT_LT(f.chi2, 1e-20);
}

TEST(ScalingFit, RecoversTheCrossoverFormWithinItsErrors) {
  const std::vector<double> P = pressures(40);
  for (unsigned long seed : {1ul, 2ul, 3ul}) {
    const ScalingFit f = fit_scaling(P, synthetic(P, kCrossover, 1e-3, seed), true);
    ASSERT_TRUE(f.valid) << f.message;
    EXPECT_GT(f.chi_err, 0);
    EXPECT_LT(std::abs(f.G0 - kCrossover.G0), 4 * f.G0_err) << "seed " << seed;
    EXPECT_LT(std::abs(f.b - kCrossover.b), 4 * f.b_err) << "seed " << seed;
    EXPECT_LT(std::abs(f.chi - kCrossover.chi), 4 * f.chi_err) << "seed " << seed;
    EXPECT_LT(std::abs(f.c - kCrossover.c), 4 * f.c_err) << "seed " << seed;
    EXPECT_LT(std::abs(f.beta - kCrossover.beta), 4 * f.beta_err) << "seed " << seed;
    // Errors of the size 1e-3 relative noise gives on 40 points (chi to ~0.05), not 1e-9 or 1.
    EXPECT_GT(f.chi_err, 1e-3);
    EXPECT_LT(f.chi_err, 0.2);
  }
}

TEST(ScalingFit, RecoversThePowerLawForm) {
  const Truth t{1e-3, 0.8, 0.5, 0.0, 0.0};  // disks: G - G0 ~ P^0.5
  const std::vector<double> P = pressures(25);
  const ScalingFit f = fit_scaling(P, synthetic(P, t, 0.0, 1), false);
  ASSERT_TRUE(f.valid) << f.message;
  EXPECT_FALSE(f.crossover);
  EXPECT_NEAR(f.G0, t.G0, 1e-6 * t.G0);
  EXPECT_NEAR(f.b, t.b, 1e-6 * t.b);
  EXPECT_NEAR(f.chi, t.chi, 1e-6);
  EXPECT_TRUE(std::isnan(f.c) && std::isnan(f.beta));
}

TEST(ScalingFit, GivenErrorsWeightTheResiduals) {
  // chi^2 with the true errors is ~ the number of degrees of freedom.
  const std::vector<double> P = pressures(60);
  const std::vector<double> G = synthetic(P, kCrossover, 1e-3, 7);
  std::vector<double> err(P.size());
  for (size_t i = 0; i < P.size(); ++i) {
    err[i] = 1e-3 * scaling_form(P[i], kCrossover.G0, kCrossover.b, kCrossover.chi, kCrossover.c, kCrossover.beta);
  }
  const ScalingFit f = fit_scaling(P, G, true, err);
  ASSERT_TRUE(f.valid) << f.message;
  const double dof = static_cast<double>(P.size() - 5);
  EXPECT_GT(f.chi2, dof - 5 * std::sqrt(2 * dof));
  EXPECT_LT(f.chi2, dof + 5 * std::sqrt(2 * dof));
}

// Data with no crossover (a pure power law with noise): the crossover form can only push c P^(chi
// - beta) out of the data (c -> 0 or chi - beta -> infinity; the N = 128, R = 1.5 ensemble gave beta =
// -2.5e216 +- 0). That is no crossover fit: not valid, with a message, and every number of a valid
// fit is finite with its crossover pressure inside the data.
TEST(ScalingFit, ACrossoverOutsideTheDataIsNotAFit) {
  const Truth t{1e-3, 0.8, 1.0, 0.0, 0.0};
  const std::vector<double> P = pressures(26);
  for (unsigned long seed : {1ul, 2ul, 3ul, 4ul}) {
    const ScalingFit f = fit_scaling(P, synthetic(P, t, 3e-2, seed), true);
    if (!f.valid) {
      EXPECT_FALSE(f.message.empty());
      continue;
    }
    for (double v : {f.G0, f.b, f.chi, f.c, f.beta, f.G0_err, f.b_err, f.chi_err, f.c_err, f.beta_err}) {
      EXPECT_TRUE(std::isfinite(v)) << "seed " << seed;
    }
    const double P_star = std::pow(f.c, -1 / (f.chi - f.beta));
    EXPECT_GE(P_star, P.front()) << "seed " << seed << ": c " << f.c << ", chi " << f.chi << ", beta " << f.beta;
    EXPECT_LE(P_star, P.back()) << "seed " << seed << ": c " << f.c << ", chi " << f.chi << ", beta " << f.beta;
  }
}

TEST(ScalingFit, TooFewPointsIsNotAFit) {
  const ScalingFit f = fit_scaling({1e-6, 1e-5, 1e-4}, {1e-3, 2e-3, 4e-3}, true);
  EXPECT_FALSE(f.valid);
  EXPECT_FALSE(f.message.empty());
}

}  // namespace
}  // namespace phigamma
