// Tests of src/model/stress.cpp on force-balanced packings (issue 2, acceptance 3, second half):
// the Love tensor gives P and, at torque balance, Sigma = -S_xy (MODEL.md section 7).
#include <gtest/gtest.h>

#include <cstdio>

#include "model/stress.hpp"
#include "support/jammed_packings.hpp"

namespace phigamma {
namespace {

class LoveBalance : public ::testing::TestWithParam<double> {};

TEST_P(LoveBalance, LoveStressEqualsPressureAndShearStressAtBalance) {
  const double R = GetParam();
  for (std::uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CompressionResult& c = test::jammed(16, R, 1e-4, seed);
    ASSERT_TRUE(c.converged) << c.message;
    const Packing& p = c.packing;
    const auto terms = test::active_terms_of(p);
    ASSERT_LT(gradient(terms, p.n_dof()).cwiseAbs().maxCoeff(), 1e-13);  // force and torque balance
    const double P = pressure(terms, p.box);
    const double Sigma = shear_stress(terms, p.box);
    const Eigen::Matrix2d S = love_stress(terms, p.box);
    const double e_P = std::abs(0.5 * (S(0, 0) + S(1, 1)) - P) / P;
    const double e_S = std::abs(Sigma + S(0, 1)) / P;
    std::printf("[ measured ] Love N=16 R=%.1f P=1e-4 seed %d: |P_love - P|/P = %.1e, "
                "|Sigma + S_xy|/P = %.1e (Sigma/P = %.3e)\n",
                R, static_cast<int>(seed), e_P, e_S, Sigma / P);
    EXPECT_LT(e_P, 1e-10);
    EXPECT_LT(e_S, 1e-10);
    EXPECT_EQ(S(0, 1), S(1, 0));
    // The identity is not trivially satisfied: the shear stress of a random jammed state is O(P).
    EXPECT_GT(std::abs(Sigma), 1e-6 * P);
  }
}

INSTANTIATE_TEST_SUITE_P(N16, LoveBalance, ::testing::Values(1.0, 1.5, 2.0),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return "R" + std::to_string(int(info.param * 100));
                         });

}  // namespace
}  // namespace phigamma
