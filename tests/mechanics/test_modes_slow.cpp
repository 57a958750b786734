// Slow tests of src/mechanics/modes.cpp (label "slow"): issue 3, acceptance 4 (and 3 on the same
// packings) for 20 seeds at P = 1e-7: N = 16 circulo-lines (R = 1.5, 2; 100-150 s each, because a
// few seeds need millions of FIRE iterations) and N = 64 at R = 1, 1.5, 2.
#include <gtest/gtest.h>

#include "mechanics/modes_checks.hpp"

namespace phigamma {
namespace {

class CountingN16 : public ::testing::TestWithParam<double> {};

TEST_P(CountingN16, IsostaticAfterQuarticModesForNinetyPercentOfSeeds) {
  test::check_counting_ensemble(16, GetParam(), 20);
}

INSTANTIATE_TEST_SUITE_P(Acceptance4, CountingN16, ::testing::Values(1.5, 2.0),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return "R" + std::to_string(int(info.param * 100));
                         });

class CountingN64 : public ::testing::TestWithParam<double> {};

TEST_P(CountingN64, IsostaticAfterQuarticModesForNinetyPercentOfSeeds) {
  test::check_counting_ensemble(64, GetParam(), 20);
}

INSTANTIATE_TEST_SUITE_P(Acceptance4, CountingN64, ::testing::Values(1.0, 1.5, 2.0),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return "R" + std::to_string(int(info.param * 100));
                         });

}  // namespace
}  // namespace phigamma
