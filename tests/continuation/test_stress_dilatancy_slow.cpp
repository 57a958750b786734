// Slow tests of src/continuation/stress_dilatancy.cpp (label "slow"): issue 4, acceptance 1 and 5 on
// N = 16 ensembles of six seeds, including the seeds whose paths have jump changes (a jump's
// relaxation takes 25-60 s at P <= 1e-6 with the current engine).
#include <gtest/gtest.h>

#include "continuation/continuation_checks.hpp"

namespace phigamma {
namespace {

using Case = test::SeedsCase;

const std::vector<std::uint64_t> kSeeds = {1, 2, 3, 4, 5, 6};

class DecompositionSlow : public ::testing::TestWithParam<Case> {};

TEST_P(DecompositionSlow, TermsSumToTheLinearResponseGN16) {
  const Case& c = GetParam();
  const test::DecompositionStats st = test::decomposition_case(c.N, c.R, c.P, c.seeds, test::NoStart::is_skipped);
  EXPECT_GT(st.samples, 0);
}

std::vector<Case> decomposition_cases() {
  std::vector<Case> out;
  for (double R : {1.5, 2.0})
    for (double P : {1e-6, 1e-4, 1e-3}) out.push_back({16, R, P, kSeeds});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Acceptance1, DecompositionSlow, ::testing::ValuesIn(decomposition_cases()), test::seeds_case_label);

class DilatancySlow : public ::testing::TestWithParam<Case> {};

TEST_P(DilatancySlow, StressRatioEqualsDilatancyN16) {
  const Case& c = GetParam();
  const test::DilatancyStats st = test::dilatancy_case(c.N, c.R, c.P, c.seeds, true, test::NoStart::is_skipped);
  EXPECT_GT(st.stencils, st.stencils_split);
  EXPECT_GE(st.samples, 10);
}

INSTANTIATE_TEST_SUITE_P(Acceptance5, DilatancySlow, ::testing::Values(Case{16, 1.5, 1e-7, kSeeds}, Case{16, 2.0, 1e-7, kSeeds}),
                         test::seeds_case_label);

}  // namespace
}  // namespace phigamma
