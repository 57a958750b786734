// Slow tests of src/mechanics/linear_response.cpp (label "slow"): issue 3, acceptance 1 for N = 64
// circulo-lines (R = 1.5, 2 at P = 1e-6 and 1e-3).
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

}  // namespace
}  // namespace phigamma
