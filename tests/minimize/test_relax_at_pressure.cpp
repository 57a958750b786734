// Tests of src/minimize/relax_at_pressure.cpp: the enthalpy's derivatives by finite differences,
// and the trust-region relaxation against FIRE on the enthalpy.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "minimize/relax_at_pressure.hpp"
#include "model/affine.hpp"
#include "model/stress.hpp"
#include "support/jammed_packings.hpp"

namespace phigamma {
namespace {

constexpr double kP = 1e-3;

class EnthalpyCase : public ::testing::TestWithParam<double> {};

// Gradient against central differences of the value, Hessian against central differences of the
// gradient, at a generic point near a jammed packing (the box and every coordinate moved).
TEST_P(EnthalpyCase, DerivativesMatchFiniteDifferences) {
  const CompressionResult& j = test::jammed(6, GetParam(), kP, 1);
  ASSERT_TRUE(j.converged) << j.message;
  const DenseObjective f = enthalpy_objective(j.packing, kP);
  const int n = j.packing.n_dof() + 1;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  Eigen::VectorXd x(n);
  x.head(n - 1) = j.packing.q;
  x[n - 1] = 0.0;
  for (int a = 0; a < n; ++a) x[a] += u(rng);
  DenseEvaluation e, ep, em;
  f(x, e);
  ASSERT_TRUE(std::isfinite(e.value));
  const double h = 1e-6;
  double g_err = 0, g_scale = e.gradient.cwiseAbs().maxCoeff();
  double H_err = 0, H_scale = e.hessian.cwiseAbs().maxCoeff();
  for (int a = 0; a < n; ++a) {
    Eigen::VectorXd xp = x, xm = x;
    xp[a] += h;
    xm[a] -= h;
    f(xp, ep);
    f(xm, em);
    g_err = std::max(g_err, std::abs((ep.value - em.value) / (2 * h) - e.gradient[a]));
    H_err = std::max(H_err, ((ep.gradient - em.gradient) / (2 * h) - e.hessian.col(a)).cwiseAbs().maxCoeff());
  }
  std::printf("[ measured ] R = %g: gradient error %.1e of %.1e, Hessian error %.1e of %.1e\n", GetParam(), g_err,
              g_scale, H_err, H_scale);
  EXPECT_LT(g_err, 1e-6 * g_scale);
  EXPECT_LT(H_err, 1e-6 * H_scale);
  EXPECT_LT((e.hessian - e.hessian.transpose()).cwiseAbs().maxCoeff(), 1e-12 * H_scale);
}

// From a jammed packing sheared by 1e-3 (no longer at P_t), both relaxations converge to the same
// state at the target pressure.
TEST_P(EnthalpyCase, TrustRegionAndFireAgree) {
  const CompressionResult& j = test::jammed(6, GetParam(), kP, 1);
  ASSERT_TRUE(j.converged) << j.message;
  Packing start = j.packing;
  apply_shear(start, 1e-3);
  Packing by_fire = start, by_tr = start;
  const RelaxResult rf = relax_at_pressure(by_fire, kP);
  const RelaxResult rt = relax_at_pressure_trust_region(by_tr, kP);
  ASSERT_TRUE(rf.converged) << rf.message;
  ASSERT_TRUE(rt.converged) << rt.message;
  const double P_fire = pressure(test::active_terms_of(by_fire), by_fire.box);
  const double P_tr = pressure(test::active_terms_of(by_tr), by_tr.box);
  std::printf("[ measured ] R = %g: trust region %d iterations, FIRE %ld; P - P_t %.1e (FIRE %.1e), L %.1e apart\n",
              GetParam(), rt.newton_iterations, rf.fire_iterations, P_tr - kP, P_fire - kP,
              by_tr.box.L - by_fire.box.L);
  EXPECT_NEAR(P_tr, kP, 1e-6 * kP);
  EXPECT_LT(test::max_residual(by_tr), 1e-7 * kP);  // the hand-over tolerance of both
  EXPECT_NEAR(by_tr.box.L, by_fire.box.L, 1e-7 * by_fire.box.L);
  EXPECT_NEAR(rt.energy, rf.energy, 1e-5 * rf.energy);
  EXPECT_LT(rt.newton_iterations, 200);
}

INSTANTIATE_TEST_SUITE_P(N6, EnthalpyCase, ::testing::Values(1.0, 2.0), [](const auto& info) {
  return info.param == 1.0 ? std::string("disks") : std::string("R2");
});

}  // namespace
}  // namespace phigamma
