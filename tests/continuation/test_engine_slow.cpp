// Slow tests of src/continuation/engine.cpp (label "slow"): issue 4, acceptance 2 and 3 on N = 16
// ensembles of six seeds over gamma 0 -> 0.05, including the seeds whose paths have jump changes
// (a jump's relaxation takes 25-60 s at low pressure with the current engine).
#include <gtest/gtest.h>

#include <ostream>

#include "continuation/continuation_checks.hpp"

namespace phigamma {
namespace {

struct Case {
  PathKind kind;
  int N;
  double R;
  double P;
};

void PrintTo(const Case& c, std::ostream* os) { *os << to_string(c.kind) << "_" << test::case_label(c.N, c.R, c.P); }

std::string label_of(const ::testing::TestParamInfo<Case>& info) {
  return to_string(info.param.kind) + "_" + test::case_label(info.param.N, info.param.R, info.param.P);
}

const std::vector<std::uint64_t> kSeeds = {1, 2, 3, 4, 5, 6};

class PressurePathSlow : public ::testing::TestWithParam<Case> {};

TEST_P(PressurePathSlow, StatesAreForceBalancedAtTheTargetPressureN16) {
  const Case c = GetParam();
  const test::BalanceStats st =
      test::pressure_balance_case(c.N, c.R, c.P, kSeeds, 0.05, {0.01, 0.02, 0.03, 0.04}, test::NoStart::is_incomplete);
  EXPECT_GT(st.states, 0);
}

INSTANTIATE_TEST_SUITE_P(Acceptance2, PressurePathSlow,
                         ::testing::Values(Case{PathKind::pressure, 16, 1.5, 1e-5}, Case{PathKind::pressure, 16, 2.0, 1e-5},
                                           Case{PathKind::pressure, 16, 1.5, 1e-3}, Case{PathKind::pressure, 16, 2.0, 1e-3}),
                         label_of);

class EventsSlow : public ::testing::TestWithParam<Case> {};

TEST_P(EventsSlow, AreLocatedAndClassifiedN16) {
  const Case c = GetParam();
  const std::string label = to_string(c.kind) + "_" + test::case_label(c.N, c.R, c.P);
  test::SeedTally tally;
  test::EventStats st;
  for (std::uint64_t seed : kSeeds) {
    const CompressionResult& j = test::jammed(c.N, c.R, c.P, seed);
    const std::string sl = label + "_seed" + std::to_string(seed);
    if (!j.converged) {
      tally.no_start(j, sl);
      continue;
    }
    const PathResult r = follow_path(j.packing, test::path_options(c.kind, c.P, 0.05, {}, SampleDetail::moduli));
    tally.add(r, sl);
    if (!r.completed && !(c.kind == PathKind::phi && r.unjammed)) continue;
    test::check_records(r, c.kind, sl);
    test::check_events(r, c.kind, c.P, sl, st);
  }
  st.print(label + " (all seeds)");
  if (c.kind == PathKind::pressure) tally.expect_most(label);
  EXPECT_GT(st.point + st.jump, 0);
}

INSTANTIATE_TEST_SUITE_P(Acceptance3, EventsSlow,
                         ::testing::Values(Case{PathKind::pressure, 16, 1.5, 1e-5}, Case{PathKind::pressure, 16, 2.0, 1e-5},
                                           Case{PathKind::pressure, 16, 1.5, 1e-4}, Case{PathKind::pressure, 16, 2.0, 1e-4},
                                           Case{PathKind::phi, 16, 1.5, 1e-4}, Case{PathKind::phi, 16, 2.0, 1e-4},
                                           Case{PathKind::pressure, 16, 1.0, 1e-4}, Case{PathKind::phi, 16, 1.0, 1e-4}),
                         label_of);

}  // namespace
}  // namespace phigamma
