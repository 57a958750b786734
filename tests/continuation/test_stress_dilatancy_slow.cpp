// Slow tests of src/continuation/stress_dilatancy.cpp (label "slow"): issue 4, acceptance 1 and 5 on
// N = 16 ensembles of six seeds, including the seeds whose paths have jump changes (a jump's
// relaxation takes 25-60 s at P <= 1e-6 with the current engine).
#include <gtest/gtest.h>

#include <ostream>

#include "continuation/continuation_checks.hpp"

namespace phigamma {
namespace {

struct Case {
  int N;
  double R;
  double P;
};

void PrintTo(const Case& c, std::ostream* os) { *os << test::case_label(c.N, c.R, c.P); }

std::string label_of(const ::testing::TestParamInfo<Case>& info) {
  return test::case_label(info.param.N, info.param.R, info.param.P);
}

const std::vector<std::uint64_t> kSeeds = {1, 2, 3, 4, 5, 6};

class DecompositionSlow : public ::testing::TestWithParam<Case> {};

TEST_P(DecompositionSlow, TermsSumToTheLinearResponseGN16) {
  const Case c = GetParam();
  test::SeedTally tally;
  test::DecompositionStats st;
  for (std::uint64_t seed : kSeeds) {
    const test::PathCase pc{c.N, c.R, c.P, seed};
    const CompressionResult& j = test::jammed(c.N, c.R, c.P, seed);
    if (!j.converged) {  // compression to P <= 1e-7 fails for some seeds (not under test here)
      std::printf("[ measured ] %s: compression failed (%s), seed skipped\n", test::seed_label(pc).c_str(),
                  j.message.c_str());
      continue;
    }
    const PathResult r = follow_path(
        j.packing, test::path_options(PathKind::pressure, c.P, 0.02, {0.005, 0.01, 0.015}, SampleDetail::decomposition));
    tally.add(r, test::seed_label(pc));
    if (!r.completed) continue;
    test::check_decomposition(r, test::seed_label(pc), st);
  }
  tally.expect_most(test::case_label(c.N, c.R, c.P));
  std::printf("[ measured ] decomposition %s: %d samples (+%d at folds), max |G1+G2+G3-G| / scale %.2e, "
              "/ |G| %.2e\n",
              test::case_label(c.N, c.R, c.P).c_str(), st.samples, st.at_folds, st.max_rel, st.max_rel_G);
  EXPECT_GT(st.samples, 0);
}

std::vector<Case> decomposition_cases() {
  std::vector<Case> out;
  for (double R : {1.5, 2.0})
    for (double P : {1e-6, 1e-4, 1e-3}) out.push_back({16, R, P});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Acceptance1, DecompositionSlow, ::testing::ValuesIn(decomposition_cases()), label_of);

class DilatancySlow : public ::testing::TestWithParam<Case> {};

TEST_P(DilatancySlow, StressRatioEqualsDilatancyN16) {
  const Case c = GetParam();
  const test::DilatancyStats st = test::dilatancy_case(c.N, c.R, c.P, kSeeds, true, true);
  EXPECT_GT(st.stencils, st.stencils_split);
  EXPECT_GE(st.samples, 10);
}

INSTANTIATE_TEST_SUITE_P(Acceptance5, DilatancySlow, ::testing::Values(Case{16, 1.5, 1e-7}, Case{16, 2.0, 1e-7}),
                         label_of);

}  // namespace
}  // namespace phigamma
