// Slow tests of src/mechanics/linear_response.cpp (label "slow"): issue 3, acceptance 1 for N = 64
// circulo-lines (R = 1.5, 2 at P = 1e-6 and 1e-3), and for N = 128-512 (issue 6, large N), all on
// the sparse path (more than 100 free dofs).
#include <gtest/gtest.h>

#include "mechanics/linear_response_checks.hpp"

namespace phigamma {
namespace {

struct Case {
  double R;
  double P;
};

class LinearResponseSlow : public ::testing::TestWithParam<Case> {};

TEST_P(LinearResponseSlow, RelaxedResponsesMatchStepsN64) {
  test::check_responses(64, GetParam().R, GetParam().P, 1);
}

INSTANTIATE_TEST_SUITE_P(Acceptance1, LinearResponseSlow,
                         ::testing::Values(Case{1.5, 1e-6}, Case{1.5, 1e-3}, Case{2.0, 1e-6},
                                           Case{2.0, 1e-3}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return test::case_label(64, info.param.R, info.param.P);
                         });

struct LargeCase {
  int N;
  double R;
  double P;
};

class LinearResponseLargeN : public ::testing::TestWithParam<LargeCase> {};

TEST_P(LinearResponseLargeN, RelaxedResponsesMatchSteps) {
  test::check_responses(GetParam().N, GetParam().R, GetParam().P, 1);
}

INSTANTIATE_TEST_SUITE_P(SparsePath, LinearResponseLargeN,
                         ::testing::Values(LargeCase{128, 1.5, 1e-4}, LargeCase{256, 1.0, 1e-4},
                                           LargeCase{512, 1.0, 1e-3}),
                         [](const ::testing::TestParamInfo<LargeCase>& info) {
                           return test::case_label(info.param.N, info.param.R, info.param.P);
                         });

}  // namespace
}  // namespace phigamma
