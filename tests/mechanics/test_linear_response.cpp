// Tests of src/mechanics/linear_response.cpp (issue 3, acceptance 1): G and the other relaxed
// responses against strain and compression steps with re-minimisation (strain_steps.cpp), on
// force-balanced packings N = 6, 16 (three seeds) and N = 64 disks; the N = 64 circulo-lines are in
// test_linear_response_slow.cpp.
#include <gtest/gtest.h>

#include "mechanics/linear_response_checks.hpp"

namespace phigamma {
namespace {

struct Case {
  int N;
  double R;
  double P;
  int seeds;
};

class LinearResponseCase : public ::testing::TestWithParam<Case> {};

TEST_P(LinearResponseCase, RelaxedResponsesMatchSteps) {
  const Case c = GetParam();
  test::check_responses(c.N, c.R, c.P, c.seeds);
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (int N : {6, 16})
    for (double R : {1.0, 1.5, 2.0})
      for (double P : {1e-6, 1e-3}) out.push_back({N, R, P, 3});
  out.push_back({64, 1.0, 1e-6, 1});
  out.push_back({64, 1.0, 1e-3, 1});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Acceptance1, LinearResponseCase, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return test::case_label(info.param.N, info.param.R, info.param.P);
                         });

// FAILS with the current src/mechanics/linear_response.cpp (see the report of the test session).
// N = 16, R = 2 at P = 1e-7, seed 9: the Hessian has a quartic mode with eigenvalue 7.6e-9
// (~0.08 P), below the cut tau = 1e-9 lambda_max = 8.5e-9 of MODEL.md 8. linear_response drops it
// although Xi has weight 1.5e-6 on it (xi_on_dropped), and returns G = 8.76614e-3 instead of
// 8.76565e-3 (strain steps: 8.765654e-3; the same pseudo-inverse with threshold 1e-10 gives
// 8.765655e-3): a relative error of 5.5e-5, silently. At P <~ 1e-7 quartic eigenvalues ~P reach the
// relative cut; a dropped mode carrying Xi weight should at least be flagged (NaN / status).
TEST(LinearResponse, KeepsSoftQuarticModesAtLowPressure) {
  const CompressionResult& c = test::jammed(16, 2.0, 1e-7, 9);
  ASSERT_TRUE(c.converged) << c.message;
  EXPECT_TRUE(test::check_shear_response(c.packing, "N16_R200_P1em07_seed9"));
}

}  // namespace
}  // namespace phigamma
