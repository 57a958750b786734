// Tests of src/model/stress.cpp: P = -dU/dA and Sigma = (1/A) dU/dgamma by finite affine maps, and
// the Love-tensor identities that hold in any configuration (MODEL.md section 7).
#include <gtest/gtest.h>

#include "model/stress.hpp"
#include "support/random_states.hpp"

namespace phigamma {
namespace {

using test::fresh_energy;
using test::fresh_terms;
using test::random_state;

struct Case {
  int N;
  double R;
  double gamma;
};

class StressCase : public ::testing::TestWithParam<Case> {};

TEST_P(StressCase, PressureIsMinusDerivativeOfEnergyWithArea) {
  const Case c = GetParam();
  const Packing p = random_state(c.N, c.R, 0.85, c.gamma, 31u);
  const double P = pressure(fresh_terms(p), p.box);
  ASSERT_GT(P, 0.0);
  const double h = 1e-5;
  Packing pp = p, pm = p;
  apply_scaling(pp, 1 + h);
  apply_scaling(pm, 1 - h);
  const double P_fd = -(fresh_energy(pp) - fresh_energy(pm)) / (pp.box.area() - pm.box.area());
  EXPECT_NEAR(P_fd, P, 1e-8 * P);
}

TEST_P(StressCase, ShearStressIsAffineDerivativeOfEnergy) {
  const Case c = GetParam();
  const Packing p = random_state(c.N, c.R, 0.85, c.gamma, 37u);
  const double S = shear_stress(fresh_terms(p), p.box);
  const double h = 1e-5;
  Packing pp = p, pm = p;
  apply_shear(pp, h);
  apply_shear(pm, -h);
  const double S_fd = (fresh_energy(pp) - fresh_energy(pm)) / (2 * h * p.box.area());
  EXPECT_NEAR(S_fd, S, 1e-7 * pressure(fresh_terms(p), p.box));
}

TEST_P(StressCase, LovePressureEqualsVirialPressureAnywhere) {
  const Case c = GetParam();
  const Packing p = random_state(c.N, c.R, 0.85, c.gamma, 41u);
  const auto terms = fresh_terms(p);
  const Eigen::Matrix2d S = love_stress(terms, p.box);
  const double P = pressure(terms, p.box);
  EXPECT_NEAR(0.5 * (S(0, 0) + S(1, 1)), P, 1e-14 * P);
  EXPECT_EQ(S(0, 1), S(1, 0));
}

TEST_P(StressCase, ShearStressPlusLoveXyIsTheTorqueTerm) {
  // Sigma + S_xy = -(1/2A) sum_k tau_k cos(2 theta_k) for any configuration (MODEL.md 7 (ii)).
  const Case c = GetParam();
  const Packing p = random_state(c.N, c.R, 0.85, c.gamma, 43u);
  const auto terms = fresh_terms(p);
  const Eigen::VectorXd g = gradient(terms, p.n_dof());
  double torque_term = 0;
  for (int i = 0; i < p.N(); ++i) {
    if (p.dof_theta(i) >= 0) torque_term += -g[p.dof_theta(i)] * std::cos(2 * p.theta(i));
  }
  torque_term *= -1.0 / (2 * p.box.area());
  const double lhs = shear_stress(terms, p.box) + love_stress(terms, p.box)(0, 1);
  EXPECT_NEAR(lhs, torque_term, 1e-13 * pressure(terms, p.box));
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (int N : {6, 16})
    for (double R : {1.0, 1.5, 2.0})
      for (double g : {0.0, 0.3, 0.9}) out.push_back({N, R, g});
  return out;
}

INSTANTIATE_TEST_SUITE_P(AllShapes, StressCase, ::testing::ValuesIn(cases()));

}  // namespace
}  // namespace phigamma
