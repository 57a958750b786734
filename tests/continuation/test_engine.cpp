// Tests of src/continuation/engine.cpp (issue 4, acceptance 2 and 3): force balance and P = P_t
// along fixed-pressure paths, and the location and classification of events along pressure and
// fixed-phi paths of N = 6 and 16 packings; larger ensembles are in test_engine_slow.cpp.
#include <gtest/gtest.h>

#include <cstdlib>
#include <ostream>

#include "continuation/continuation_checks.hpp"

namespace phigamma {
namespace {

using Case = test::SeedsCase;

// ---- Acceptance 2: states of pressure paths are force balanced and at P_t (P_t >= 1e-5, see
// kTolPressure for the precision floor of P at low pressure).

class PressurePath : public ::testing::TestWithParam<Case> {};

TEST_P(PressurePath, StatesAreForceBalancedAtTheTargetPressure) {
  const Case& c = GetParam();
  test::SeedTally tally;
  test::BalanceStats st;
  for (std::uint64_t seed : c.seeds) {
    const test::PathCase pc{c.N, c.R, c.P, seed};
    const CompressionResult& j = test::jammed(c.N, c.R, c.P, seed);
    ASSERT_TRUE(j.converged) << j.message;
    EngineOptions o = test::path_options(PathKind::pressure, c.P, 0.02, {0.005, 0.01, 0.015}, SampleDetail::basic);
    o.keep_sample_states = true;
    const PathResult r = follow_path(j.packing, o);
    tally.add(r, test::seed_label(pc));
    if (!r.completed) continue;
    test::check_records(r, PathKind::pressure, test::seed_label(pc));
    test::check_pressure_balance(r, c.P, test::seed_label(pc), st);
  }
  tally.expect_most(test::case_label(c.N, c.R, c.P));
  EXPECT_GT(st.states, 0);
}

std::vector<Case> balance_cases() {
  std::vector<Case> out;
  for (double R : {1.0, 1.5, 2.0})
    for (double P : {1e-5, 1e-3}) out.push_back({6, R, P, {1, 2, 3}});
  for (double R : {1.5, 2.0})
    for (double P : {1e-5, 1e-3}) out.push_back({16, R, P, {1, 3}});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Acceptance2, PressurePath, ::testing::ValuesIn(balance_cases()), test::seeds_case_label);

// ---- Acceptance 3: events located to 1e-10 in gamma; point changes continuous with a jump in G;
// jump changes lower the energy (fixed phi) or the enthalpy (fixed P).

struct EventCase {
  PathKind kind;
  int N;
  double R;
  double P;  ///< P_t of pressure paths, pressure of the start state of phi paths
  double gamma_end;
  std::vector<std::uint64_t> seeds;
};

void PrintTo(const EventCase& c, std::ostream* os) {
  *os << to_string(c.kind) << "_" << test::case_label(c.N, c.R, c.P);
}

class Events : public ::testing::TestWithParam<EventCase> {
 protected:
  /// Follow the path of every seed and apply the selected checks of check_events.
  void run(unsigned checks) {
    const EventCase& c = GetParam();
    const std::string label = to_string(c.kind) + "_" + test::case_label(c.N, c.R, c.P);
    test::SeedTally tally;
    test::EventStats st;
    for (std::uint64_t seed : c.seeds) {
      const CompressionResult& j = test::jammed(c.N, c.R, c.P, seed);
      ASSERT_TRUE(j.converged) << j.message;
      const PathResult r =
          follow_path(j.packing, test::path_options(c.kind, c.P, c.gamma_end, {}, SampleDetail::moduli));
      const std::string sl = label + "_seed" + std::to_string(seed);
      tally.add(r, sl);
      // Fixed-phi paths of small packings may shear the packing until it unjams: the engine stops
      // there (completed = false, unjammed). Their events up to that point are still checked.
      if (!r.completed && !(c.kind == PathKind::phi && r.unjammed)) continue;
      if (checks & test::check_classification) test::check_records(r, c.kind, sl);
      test::check_events(r, c.kind, c.P, sl, st, checks);
    }
    st.print(label + " (all seeds)");
    if (c.kind == PathKind::pressure) tally.expect_most(label);
    EXPECT_GT(st.point + st.jump, 0) << "no events: the test checks nothing";
  }
};

// Located to 1e-10 in gamma (the triggering test function changes sign within the window).
TEST_P(Events, AreLocatedTo1em10) { run(test::check_location); }

// Point changes: boundary terms only, U and Sigma continuous, G jumps; jump changes lower U (fixed
// phi) or the enthalpy (fixed P); records consistent.
TEST_P(Events, AreClassifiedAsPointOrJumpChanges) { run(test::check_classification); }

// The states on both sides of every event are force balanced with the true energy (a contact the
// engine did not see closing, or a phantom term it kept, shows up here).
TEST_P(Events, StatesOnBothSidesAreForceBalanced) { run(test::check_balance); }

std::string event_label(const ::testing::TestParamInfo<EventCase>& info) {
  return to_string(info.param.kind) + "_" + test::case_label(info.param.N, info.param.R, info.param.P);
}

std::vector<EventCase> event_cases() {
  std::vector<EventCase> out;
  for (double R : {1.5, 2.0})
    for (double P : {1e-5, 1e-4, 1e-3}) out.push_back({PathKind::pressure, 6, R, P, 0.05, {1, 2, 3, 4}});
  out.push_back({PathKind::pressure, 16, 1.5, 1e-4, 0.02, {1, 4}});
  out.push_back({PathKind::pressure, 16, 2.0, 1e-4, 0.02, {1, 6}});
  out.push_back({PathKind::phi, 6, 1.5, 1e-4, 0.05, {1, 2, 3, 4}});
  out.push_back({PathKind::phi, 6, 2.0, 1e-4, 0.05, {1, 2, 3, 4}});
  out.push_back({PathKind::phi, 16, 1.5, 1e-4, 0.02, {1, 4}});
  // Disks: contacts close along these paths (N = 16, seed 1: three jump changes each).
  out.push_back({PathKind::pressure, 16, 1.0, 1e-4, 0.05, {1}});
  out.push_back({PathKind::phi, 16, 1.0, 1e-4, 0.05, {1}});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Acceptance3, Events, ::testing::ValuesIn(event_cases()), event_label);

// Fixed-phi paths on which the packing unjams (N = 6 disks seed 1, N = 6 R = 1.5 seed 3, P = 1e-4
// at the start): the end of the path must be a status (completed = false, unjammed, a message and
// the jump change recorded), never a crash (STYLE.md, Errors). Regression test: gauged_solve() on the
// empty backbone of the unjammed network segfaulted (engine of 2026-12-14 01:51). Each path runs in
// a child process first so that a crash fails only this test.
struct UnjamCase {
  double R;
  std::uint64_t seed;
};

void PrintTo(const UnjamCase& c, std::ostream* os) { *os << "N6_R" << c.R << "_seed" << c.seed; }

class Unjamming : public ::testing::TestWithParam<UnjamCase> {};

TEST_P(Unjamming, OnAFixedPhiPathIsAStatus) {
  const UnjamCase c = GetParam();
  const CompressionResult& j = test::jammed(6, c.R, 1e-4, c.seed);
  ASSERT_TRUE(j.converged) << j.message;
  const EngineOptions o = test::path_options(PathKind::phi, 1e-4, 0.05, {}, SampleDetail::basic);
  ::testing::FLAGS_gtest_death_test_style = "threadsafe";
  EXPECT_EXIT(
      {
        follow_path(j.packing, o);
        std::exit(0);
      },
      ::testing::ExitedWithCode(0), "")
      << "follow_path crashed";
  if (HasFailure()) return;
  const PathResult r = follow_path(j.packing, o);
  std::printf("[ measured ] phi path N6 R%.1f seed %d: completed %d, message '%s', %zu events\n", c.R,
              static_cast<int>(c.seed), r.completed, r.message.c_str(), r.events.size());
  EXPECT_TRUE(r.completed || r.unjammed) << r.message;
  if (r.unjammed) {
    // The unjamming is the last event: a jump change that ends the path.
    EXPECT_FALSE(r.completed);
    EXPECT_FALSE(r.message.empty());
    ASSERT_FALSE(r.events.empty());
    EXPECT_FALSE(r.events.back().point);
    EXPECT_EQ(r.events.back().family_after, -1);
    EXPECT_LT(pressure_of(r.final_state), 1e-8);  // relaxed to U/N < 1e-20: overlaps <~ 1e-10
  }
}

INSTANTIATE_TEST_SUITE_P(Engine, Unjamming, ::testing::Values(UnjamCase{1.0, 1}, UnjamCase{1.5, 3}),
                         [](const ::testing::TestParamInfo<UnjamCase>& info) {
                           return "N6_R" + std::to_string(static_cast<int>(info.param.R * 100)) + "_seed" +
                                  std::to_string(info.param.seed);
                         });

}  // namespace
}  // namespace phigamma
