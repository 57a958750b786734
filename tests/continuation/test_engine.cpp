// Tests of src/continuation/engine.cpp (issue 4, acceptance 2 and 3): force balance and P = P_t
// along fixed-pressure paths, and the location and classification of events along pressure and
// fixed-phi paths of N = 6 and 16 packings; larger ensembles are in test_engine_slow.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <ostream>

#include "continuation/continuation_checks.hpp"
#include "support/stored_states.hpp"

namespace phigamma {
namespace {

using Case = test::SeedsCase;

// ---- Acceptance 2: states of pressure paths are force balanced and at P_t (P_t >= 1e-5, see
// kTolPressure for the precision floor of P at low pressure).

class PressurePath : public ::testing::TestWithParam<Case> {};

TEST_P(PressurePath, StatesAreForceBalancedAtTheTargetPressure) {
  const Case& c = GetParam();
  const test::BalanceStats st = test::pressure_balance_case(c.N, c.R, c.P, c.seeds, 0.02, {0.005, 0.01, 0.015}, test::NoStart::fails);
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

// ---- A network with mirror minima. Besides the path's minimum it has, with the same contacts, a
// mirror minimum and the saddle between them. Regression test: the engine's first step from this
// state (9e-3 in gamma) converged on the mirror minimum, the contact event it then located
// inside the step was on the saddle (lambda_min -2.5e-7), and the path recorded spurious events
// (the first at gamma = 0.014382) and unstable samples. Followed with 1e-4 steps, the family
// meets no event up to gamma = 0.02.

// The state after the jump change at gamma = 0.010843 of the pressure path of N = 16, R = 2,
// P = 1e-6, seed 4 (hexadecimal, exact). Its network (63 terms, no rattlers) has a soft mode,
// lambda_min = 5.2e-7 against ~1e-3 for the other families of the path.
Packing mirror_minima_state() {
  return test::stored_circulo_lines(
      2.0, 0x1.b7af51a289f3ap+2, 0x1.635624b47b6dbp-7,
      {
      0x1.9643001021f62p+2, 0x1.9030565cdabb9p+2, 0x1.07b424bb59013p-1, 0x1.376d90d6012e3p+0,
      0x1.c3d456248f9d7p+2, 0x1.89a6f44a20331p+1, 0x1.4981902e0dbd7p+2, 0x1.2ec5c7de46f3cp+2,
      0x1.0d639089991c6p-1, 0x1.7a535145d37b4p+1, 0x1.065b83ba0c10ep+0, -0x1.4ec6bc4936deap+1,
      0x1.ef4cd2c1c5dcap+2, 0x1.ea5db170a658fp+0, -0x1.09924fd0e384cp+1, 0x1.1873fe9474045p+2,
      0x1.ad5b16f525308p+0, 0x1.95ffe26ec88b5p+0, 0x1.329266b21554ap+1, 0x1.2e40cd476d6cbp+2,
      0x1.f2ea94396bfb1p+0, 0x1.d63b0f50ab523p+0, 0x1.99883db98329cp+0, 0x1.111abe410e461p+0,
      0x1.8bb725f2804ffp+2, 0x1.2998b731d25bap+1, 0x1.d5788efc67dfdp+1, 0x1.996ee713f058cp+1,
      -0x1.c611f03dd79eep-3, 0x1.0d63daf7220aap-1, 0x1.075f6167f9702p+2, 0x1.612d55bc76519p+2,
      -0x1.4ec6d2260bd59p+1, 0x1.b85371f9f2956p+1, 0x1.8f41b3d52f542p+1, -0x1.eb570ecc707e1p+0,
      0x1.5fd2c2ba3a218p+0, 0x1.cf69340d45e97p+1, 0x1.46b109a8eb782p+1, 0x1.6516296c4fc74p+2,
      0x1.cbf4cb674b5bcp+1, -0x1.4ec6d69b3f876p+1, 0x1.75af93acc1f7ep+2, 0x1.200fc88591e01p-1,
      0x1.c5c9720171f6fp+1, 0x1.de73b2519a0fbp+2, 0x1.60cce32ee5b47p+2, 0x1.07b465fa5f636p-1});
}

TEST(Engine, StaysOnTheMinimumOfANetworkWithMirrorMinima) {
  const Packing start = mirror_minima_state();
  EngineOptions o = test::path_options(PathKind::pressure, 1e-6, 0.02, {0.0125, 0.015, 0.0175}, SampleDetail::moduli);
  const PathResult r = follow_path(start, o);
  o.max_step = 1e-4;
  const PathResult fine = follow_path(start, o);
  ASSERT_TRUE(fine.completed) << fine.message;
  ASSERT_TRUE(fine.events.empty()) << "the reference path itself meets an event";
  ASSERT_TRUE(r.completed) << r.message;
  EXPECT_TRUE(r.events.empty()) << r.events.size() << " events, the first at gamma " << r.events.front().tau;
  ASSERT_EQ(r.families.size(), 1u);
  for (const Sample& s : r.families.front().samples) {
    EXPECT_GT(s.min_eigenvalue, 0.0) << "gamma " << s.gamma;
  }
  // The same minimum at the end: the steps differ, so to the corrector's precision.
  const double dq = (r.final_state.q - fine.final_state.q).cwiseAbs().maxCoeff();
  std::printf("[ measured ] mirror minima: %ld steps (%ld rejected) vs %ld, max |dq| at the end %.1e\n", r.steps,
              r.rejected_steps, fine.steps, dq);
  EXPECT_LT(dq, 1e-8);
}

// N = 6, R = 2 map (seed 1), column gamma = 0.9875: the state just after the jump change at phi =
// 0.902756. Particle 0 is a slider; under compression at fixed gamma particle 2 meets its end near
// phi = 0.90429 and only pushes it along its axis, so the new contact carries no force and its
// rate on the new network is round-off (~1e-16). The engine used to read that sign: depending on
// the steps the close was a point change, or a "jump change" (dU = the compression work over the
// jump offset) that landed on the old network and met the same contact again, 1e-6 later.
Packing slider_end_state() {
  return test::stored_circulo_lines(
      2.0, 0x1.0c34c30195a45p+2, 0x1.f99999999999ap-1,
      {0x1.935221719ea56p+2, 0x1.e3008c856c39dp+1, -0x1.a64fc851e6b4bp-2, 0x1.d18c90205eb87p+1,
       -0x1.4299afea94df6p-1, -0x1.832c0fdae3fdp+0, 0x1.30ee8915ad2d9p+2, 0x1.fa49cfb719996p+1,
       -0x1.ee66decfca6dap+0, 0x1.088db0a853e94p+1, 0x1.e50464a6fb9f9p-1, -0x1.c43270e8af6c3p-2,
       0x1.29c17bb124addp+1, 0x1.2df996b2639efp+1, -0x1.c17088d23a438p-2, 0x1.12cca9c3a93bdp+2,
       0x1.a2de22dd37341p+0, 0x1.38e1c740a237ap+0});
}

TEST(Engine, AContactThatClosesOnTheEndOfASliderIsAPointChange) {
  const Packing start = slider_end_state();
  for (double max_step : {1e-2, 3e-3, 1e-3, 3e-4, 1e-4}) {
    EngineOptions o = test::path_options(PathKind::gamma, 0.0, 0.905, {}, SampleDetail::basic);
    o.family_curvature = false;
    o.max_step = max_step;
    const PathResult r = follow_path(start, o);
    ASSERT_TRUE(r.completed) << "max_step " << max_step << ": " << r.message;
    ASSERT_EQ(r.events.size(), 1u) << "max_step " << max_step << ": the first at phi "
                                   << (r.events.empty() ? 0.0 : r.events.front().phi);
    const EventRecord& e = r.events.front();
    EXPECT_EQ(e.kind, EventKind::contact_close) << "max_step " << max_step;
    EXPECT_TRUE(e.point) << "max_step " << max_step << ": dU = " << e.dU;
    EXPECT_EQ(e.added.size(), 1u) << "max_step " << max_step;
    EXPECT_NEAR(e.phi, 0.90429, 1e-4) << "max_step " << max_step;
    std::printf("[ measured ] slider end: max_step %.0e, close at phi %.9f, |dU| %.1e\n", max_step, e.phi,
                std::abs(e.dU));
  }
}

// N = 6, R = 2 map (seed 1), column gamma = 0.6525: the state just after the point change at phi =
// 0.896801. Compressed at fixed gamma it meets an instability at phi = 0.905267 (a jump into
// another network) and, 5e-5 later on the family it lands in, an instability whose relaxation
// keeps the network: a supercritical pitchfork. There the state goes on continuously onto one of
// two mirror branches that leave the (now unstable) old one: P, lambda_min and, to O(offset^2),
// U join the old family's at the event, while G drops by 1.1e-3.
Packing two_instabilities_state() {
  return test::stored_circulo_lines(
      2.0, 0x1.0d185e89ee6afp+2, 0x1.4e147ae147ae1p-1,
      {0x1.45295df9d8e67p+2, 0x1.e1fb418159427p+1, 0x1.dd8bd1cefd372p-2, 0x1.f55b7bca15e6dp+1,
       -0x1.4e75f27a45f5cp-2, -0x1.1710e367e626cp+1, 0x1.c01ea9b38b0b1p+1, 0x1.d394843e1e6d5p+1,
       -0x1.1710e367e626cp+1, 0x1.6fa8682c02beep+0, 0x1.f7edf14fa463bp-1, -0x1.3de9979fdb7bep-2,
       0x1.c6ea68a785788p+0, 0x1.2bca499aec95bp+1, -0x1.3de9979fdb7bfp-2, 0x1.dabd12bed078dp+1,
       0x1.a9c5c5eed5ae8p+0, 0x1.35e2901c70bf2p+0});
}

/// The path of `kind` (P_t = P for pressure paths) from a stored map state to tau_end, with moduli
/// at its samples; if it completes, under check_records and the `checks` of check_events.
PathResult checked_path(const Packing& start, PathKind kind, double P, double tau_end, const std::string& label,
                        unsigned checks, test::EventStats& st) {
  const PathResult r = follow_path(start, test::path_options(kind, P, tau_end, {}, SampleDetail::moduli));
  if (r.completed) {
    test::check_records(r, kind, label);
    test::check_events(r, kind, P, label, st, checks);
  }
  return r;
}

/// A compression at fixed gamma (a map column) to phi_end under the balance and classification
/// checks.
PathResult checked_compression(const Packing& start, double phi_end, const std::string& label, test::EventStats& st) {
  return checked_path(start, PathKind::gamma, 0.0, phi_end, label, test::check_balance | test::check_classification, st);
}

// A compression at fixed gamma (a map column) through both instabilities, under the balance and
// classification checks of check_events (the Events cases are pressure and phi paths). Not the
// location check: a window past the pitchfork its corrector lands on the mirror branch, which
// touches the old family there, and finds it stable.
TEST(Engine, JumpChangesOfACompressionAtFixedGammaPassTheEventChecks) {
  test::EventStats st;
  const PathResult r = checked_compression(two_instabilities_state(), 0.907, "gamma_0.6525", st);
  ASSERT_TRUE(r.completed) << r.message;
  ASSERT_EQ(st.instability, 2) << "the test is about the two instabilities";
  // The pitchfork: no energy released (the relaxation started 1e-6 past it, where the path's work
  // is P A / phi x 1e-6 = 2.8e-7), no contact changed.
  const auto it = std::find_if(r.events.rbegin(), r.events.rend(), [](const EventRecord& ev) { return ev.kind == EventKind::instability; });
  const EventRecord& e = *it;
  EXPECT_TRUE(e.added.empty() && e.removed.empty() && e.retyped.empty());
  const double work = e.P * e.before.box.area() / e.phi * EngineOptions{}.jump_offset;
  std::printf("[ measured ] pitchfork: dU %.2e (path work over the offset %.2e), dG %.3e\n", e.dU, work, e.dG);
  EXPECT_LT(std::abs(e.dU), 1e-3 * work);
  EXPECT_NEAR(e.dG, -1.07e-3, 0.02e-3);
}

// N = 6, R = 2 map of seed 8 (41 x 101 grid), column gamma = 0.4: the jamming-line state. 1.4e-6
// into the compression the family ends in a jump change. Relaxed at the fixed box without the
// soft-mode slides, FIRE crawled for its 2e6 iterations along a nearly flat valley (curvature
// 1.3e-11) and stopped at a residual force of 2.7e-12, above the corrector's 1e-12, and the path
// ended there ("no stable family after a jump change"). The second relaxation slides along the
// soft modes and ends on a stable family (~1e5 iterations).
Packing flat_valley_state() {
  return test::stored_circulo_lines(
      2.0, 0x1.0ec4c346cb69cp+2, 0x1.999999999999ap-2,
      {0x1.fcb84316564p+1, 0x1.0c22c44a0b0a1p-1, 0x1.c81888da0a48bp+1, 0x1.ccb3581b0312ep+0, 0x1.cc4f020789f11p+1,
       -0x1.98198a8c2a2f2p-7, 0x1.2296344bccd7dp+2, 0x1.b7cd6b48a4cf9p+1, -0x1.50f5058bc7383p+0, 0x1.ef470be6ae813p+0,
       0x1.55d00190eb93ap-1, 0x1.0b13013d0fb81p-1, 0x1.c88b392b190f4p+1, 0x1.34cee7c954e6p+1, -0x1.50f510e6e953ep+0,
       0x1.84c1483318087p+0, 0x1.0587b6b551716p+1, 0x1.d4e4758237edep+1});
}

TEST(Engine, AJumpIntoANearlyFlatValleyFindsAStableFamily) {
  test::EventStats st;
  const PathResult r = checked_compression(flat_valley_state(), 0.886, "flat_valley", st);
  ASSERT_TRUE(r.completed) << r.message;
  ASSERT_GE(st.jump, 1) << "the test is about the jump change at phi = 0.8857518";
  EXPECT_FALSE(r.events.front().point);
  EXPECT_NEAR(r.events.front().phi, 0.8857518, 1e-6);
}

// N = 6, R = 2 map of seed 12 (41 x 101 grid): the jamming-line state at gamma = 0.75. Sheared at
// P0 = 1e-7, the line meets a point change at gamma = 0.764097 and then an instability at
// 0.765128. Both relaxations of that jump crawled for their 2.4e6 (enthalpy) and 2e6 (fixed box)
// FIRE iterations, towards a state with 16 contacts, one short of isostatic, and a curvature of
// -1.3e-10 at the fixed box; the corrector could not hold its family, and the jamming line ended
// there (so did the identical line of seed 20). Trust-region Newton on the enthalpy, from where
// FIRE stopped, takes it to a stable family in ~3900 iterations.
Packing fixed_pressure_crawl_state() {
  return test::stored_circulo_lines(
      2.0, 0x1.119a48bbb6c7dp+2, 0x1.8000000000000p-1,
      {0x1.95187caefe9b1p+1, 0x1.f5acff1221e65p+0, 0x1.4ab22c8f0acc4p-2, 0x1.726294ef38e1ap+1, 0x1.a3fd977236bdep-1,
       -0x1.710989ec028ddp+1, 0x1.69242c59534b2p+2, 0x1.c53966960c5cap+1, -0x1.0008771a6f008p+1, 0x1.1723ad89f7508p+2,
       0x1.ecf6bf462f71ep+1, -0x1.c39347813e0f5p+0, 0x1.49752e42b3fd0p+2, 0x1.9eddfd4942e2fp+0, -0x1.56807bcc51358p+1,
       0x1.5c69cb454285cp+1, 0x1.ced1d0804e563p+1, 0x1.242e77c344115p+0});
}

TEST(Engine, AJumpThatFireDoesNotFinishAtFixedPressureFindsAStableFamily) {
  test::EventStats st;
  const PathResult r = checked_path(fixed_pressure_crawl_state(), PathKind::pressure, 1e-7, 0.77, "fixed_pressure_crawl",
                                    test::check_balance | test::check_location | test::check_classification, st);
  ASSERT_TRUE(r.completed) << r.message;
  st.print("fixed_pressure_crawl");
  const auto it = std::find_if(r.events.begin(), r.events.end(), [](const EventRecord& e) { return !e.point; });
  ASSERT_NE(it, r.events.end()) << "the test is about the jump change at gamma = 0.765128";
  EXPECT_EQ(it->kind, EventKind::instability);
  EXPECT_NEAR(it->gamma, 0.765128, 1e-6);
  EXPECT_LT(it->dU, 0.0);
}

// N = 6, R = 2 map of seed 6 (41 x 101 grid), column gamma = 0.925: the jamming-line state.
// Compressed at fixed gamma, a rattler is caged 5.5e-6 above phi_J, in a state stable on neither
// network: a jump change. That relaxation used to be FIRE at the fixed box and the corrector, with
// none of the fallbacks of the other jumps, and failed ("corrector failed after a rattler was
// caged"; the column was empty). Both FIRE relaxations crawl there for their 2e6 iterations (a
// residual force of 1.9e-12 along a valley of curvature ~1e-12), and the trust region from where
// FIRE stopped saw the energy drop of its steps only as round-off until its acceptance test
// learned the energy's round-off (~eps |V'| L, ~1e-21 here, not eps U ~ 1e-26).
Packing caging_jump_state() {
  return test::stored_circulo_lines(
      2.0, 0x1.0e430cfce178dp+2, 0x1.d99999999999ap-1,
      {0x1.f1b3616609bbfp+2, 0x1.d8f9f4200a91fp+1, -0x1.7aa344791b823p-1, 0x1.3de2204b8b183p+2, 0x1.1ebb51f749ed1p+2,
       -0x1.28f7ebcf1565ep+1, 0x1.450ac225c9906p-2, 0x1.da5382ec9c16ep-1, -0x1.5d8bceb201c62p+2, 0x1.9e0a90c5a7251p+2,
       0x1.2395b5e82f6a8p+1, -0x1.28f7e9a35e9a9p+1, 0x1.4e871f8d82e2bp+2, 0x1.7fbbac2a839d0p+1, 0x1.a49f167c7feb6p-1,
       0x1.89fa9c437612dp+1, 0x1.1dc4ccb84466cp+0, -0x1.28f7e4439a37cp+1});
}

TEST(Engine, ACagingThatIsAJumpChangeIsRelaxedLikeTheOtherJumps) {
  // The steps of `phigamma family FILE --follow phi --to 0.999` (51 samples), which met the caging;
  // other steps meet an instability first. Stopped at P = 1e-5, past the jump.
  const Packing start = caging_jump_state();
  const double phi0 = packing_fraction(start), phi_end = 0.999;
  std::vector<double> samples;
  for (int k = 0; k < 51; ++k) samples.push_back(phi0 + (phi_end - phi0) * k / 50.0);
  EngineOptions o = test::path_options(PathKind::gamma, 0.0, phi_end, samples, SampleDetail::moduli);
  o.stop_pressure = 1e-5;
  const PathResult r = follow_path(start, o);
  ASSERT_TRUE(r.completed) << r.message;
  test::EventStats st;
  test::check_records(r, PathKind::gamma, "caging_jump");
  test::check_events(r, PathKind::gamma, 0.0, "caging_jump", st, test::check_balance | test::check_classification);
  st.print("caging_jump");
  ASSERT_FALSE(r.events.empty());
  const EventRecord& e = r.events.front();
  EXPECT_EQ(e.kind, EventKind::contact_close);
  EXPECT_FALSE(e.point);
  EXPECT_NEAR(e.phi, 0.88908027, 1e-7);
  EXPECT_LT(e.dU, 0.0);
}

// N = 16, R = 2, P = 1e-5, seed 3 (the slow EventsSlow case), followed at fixed pressure to
// gamma = 0.0331: inside the family entered at the contact closing at gamma = 0.033006. Rod 2 is
// a slider there: the frozen network takes its axial motion for a gauge mode, while the force
// along that mode grows with gamma until, near gamma = 0.03323, it passes the corrector's
// tolerance and every step fails. lambda_min is 6.1e-6 there and its zero extrapolates 3e-4
// ahead: no fold. The engine recorded that end as a fold, and the event checks failed on it (no
// zero of lambda_min). It is an instability flagged `slider_loaded` now, which they check by the
// slider's axial force.
Packing loaded_slider_state() {
  return test::stored_circulo_lines(
      2.0, 0x1.b7767d44e1472p+2, 0x1.0f27bb2fec56dp-5,
      {0x1.b967d9922b3fdp+1,  0x1.badd697cc1a2ep-2,  0x1.d344577e43ec4p-2,  0x1.a23c02c487534p+2,  0x1.5de6979b60822p+0,
       -0x1.26cf787256d3fp+1, 0x1.cd6c9354462f4p+1,  0x1.f7c264624a496p+1,  0x1.e3e9820d0925cp+1,  0x1.5a225dd407f4bp+1,
       0x1.7082f77e31b83p+2,  -0x1.4055c63f1266bp+1, 0x1.999df3b45b922p-5,  -0x1.423427ecd0294p-2, -0x1.35f72cb024daep+0,
       0x1.a5aecdd4a1dedp+0,  -0x1.b3db7f0313012p-2, -0x1.4b5ea50904f37p+1, 0x1.b04cc7d06f3dfp+1,  0x1.40ca6bb9d677ap+2,
       -0x1.405579ddda1b6p+1, 0x1.a765e104fdbc3p-2,  0x1.9fc469b2fd176p+1,  0x1.0a030d44a3794p-1,  0x1.56c98d7ae4e73p+2,
       0x1.d9b86efe45e74p+0,  -0x1.26ce93abfc2f3p+1, 0x1.871a1a5937fb7p+0,  0x1.21e707cd08190p+2,  -0x1.a7d541c66be95p-1,
       0x1.4350fcf999064p+2,  0x1.a7d47b0436d6ap+2,  -0x1.5a40cb9e112ddp+1, 0x1.85eb7860ff1dbp+2,  0x1.012a61e93d7aap+2,
       0x1.c9feb2981716ap+1,  0x1.c1113497e9b31p+0,  0x1.3b83bdbe518fdp+1,  0x1.3d8aa538ff72cp-2,  0x1.f32bad8626d9fp+1,
       0x1.2f400e3730351p+1,  -0x1.14d79cad99153p+1, 0x1.6511eeacea510p+2,  0x1.54b54fa33b68dp+2,  0x1.bef940be8ee15p-2,
       0x1.97cfd9b2dfa12p+0,  0x1.e2ef690acd43fp-1,  0x1.3d841e8cc41c8p-2});
}

TEST(Engine, TheEndOfAFamilyWhereASlidersAxialForcePassesTheToleranceIsNoFold) {
  const PathResult r = follow_path(loaded_slider_state(), test::path_options(PathKind::pressure, 1e-5, 0.0334, {}, SampleDetail::moduli));
  ASSERT_TRUE(r.completed) << r.message;
  ASSERT_FALSE(r.events.empty());
  const EventRecord& e = r.events.front();
  EXPECT_EQ(e.kind, EventKind::instability);
  EXPECT_FALSE(e.point);
  EXPECT_TRUE(e.slider_loaded);
  EXPECT_NEAR(e.gamma, 0.033232, 2e-6);
  test::EventStats st;
  test::check_records(r, PathKind::pressure, "loaded_slider");
  test::check_events(r, PathKind::pressure, 1e-5, "loaded_slider", st);
  st.print("loaded_slider");
}

// N = 6 disk map (seed 1), column gamma = 0.1925: the jamming-line state. Compressed at fixed gamma,
// a rattler is caged near phi = 0.858764 and joins the network with three contacts. With short
// steps the bisection used to stop first where the rattler presses on its cage but is still a
// rattler, and recorded that as a point change that changed no term of the network, with the
// caging 3e-11 later; with long steps it was one event.
Packing disk_cage_state() {
  return test::stored_packing(
      1.0, 0x1.740168436cc03p+1, 0x1.8a3d70a3d70a4p-3,
      {0x1.055a1c684639dp+1, 0x1.aeb38698e4247p+1, 0x1.2065d2755fe68p+1, -0x1.ff5838e06069p-2,
       0x1.d00c5c1083d02p+0, 0x1.321b3f2c5cf11p+1, 0x1.3947e0893981cp-2, 0x1.c64276a6f43f3p-3,
       0x1.adc0f67b2b285p-1, 0x1.904864eb6da8ep+0, 0x1.2a2d6c24d7b7bp+1, 0x1.4ef6dea39dfa6p+0});
}

TEST(Engine, ARattlerThatStaysARattlerOnItsCageMakesNoEvent) {
  for (double max_step : {1e-2, 1e-3, 1e-4}) {
    EngineOptions o = test::path_options(PathKind::gamma, 0.0, 0.865, {}, SampleDetail::basic);
    o.family_curvature = false;
    o.max_step = max_step;
    const PathResult r = follow_path(disk_cage_state(), o);
    ASSERT_TRUE(r.completed) << "max_step " << max_step << ": " << r.message;
    for (const EventRecord& e : r.events) {
      EXPECT_FALSE(e.added.empty() && e.removed.empty() && e.retyped.empty())
          << "max_step " << max_step << ": " << to_string(e.kind) << " at phi " << e.phi << " changes no term";
    }
    ASSERT_EQ(r.events.size(), 1u) << "max_step " << max_step;
    EXPECT_TRUE(r.events.front().point);
    EXPECT_EQ(r.events.front().added.size(), 3u) << "max_step " << max_step;
    EXPECT_NEAR(r.events.front().phi, 0.8587644704, 1e-9) << "max_step " << max_step;
  }
}

// N = 6 disk map of seed 8 (41 x 101 grid), jamming line at P_0 = 1e-7: the state at gamma = 0.85.
// At gamma = 0.85926515 a contact closes; 1e-6 later the family is unstable along a mode that
// closes a gap of 4.4e-7 (pair 2-4 on one side, its mirror 0-3 on the other). Both relaxations
// after that jump ended on the unstable family's symmetric saddle (lambda_min = -6.3e-7), where
// the mode's gain in enthalpy (~1e-19) is below FIRE's tolerance, and the line stopped there (so
// did those of seeds 11 and 15). Stepped off the saddle towards a blocking pair, the relaxation
// ends on the family that holds it. The jump releases no energy to round-off (|dU| ~ 1e-26 .. 1e-22
// of U ~ 2e-13): it is of the class of the pitchforks (README), so the classification checks,
// which ask a jump for dU != 0, are left out.
Packing symmetric_saddle_state() {
  return test::stored_packing(
      1.0, 0x1.7db9be25b49d3p+1, 0x1.b333333333334p-1,
      {0x1.10ceb9b288fa3p+1, 0x1.64f7a9e9ea7afp-3, 0x1.04266440db48dp+2, 0x1.fa4e16c956c92p+1,
       0x1.f5713210d773fp+1, 0x1.c6fa179b4591p+0, 0x1.eb083bceac03ep-1, -0x1.50c58343d6bfp-4,
       0x1.0dc41ea7cc2cdp+1, 0x1.0452b2824d2bep+1, 0x1.831ff5e23bf67p+1, 0x1.f3990cd613faep-1});
}

/// The fixed-P path at P_0 = 1e-7 from a stored jamming-line state to gamma_end, under `checks`.
PathResult checked_line_path(const Packing& start, double gamma_end, const std::string& label, unsigned checks) {
  test::EventStats st;
  return checked_path(start, PathKind::pressure, 1e-7, gamma_end, label, checks, st);
}

std::vector<EventRecord>::const_iterator first_jump(const PathResult& r) {
  return std::find_if(r.events.begin(), r.events.end(), [](const EventRecord& e) { return !e.point; });
}

TEST(Engine, AJumpOntoASymmetricSaddleStepsOffItOntoAStableFamily) {
  const PathResult r = checked_line_path(symmetric_saddle_state(), 0.87, "symmetric_saddle",
                                         test::check_balance | test::check_location);
  ASSERT_TRUE(r.completed) << r.message;
  const auto jump = first_jump(r);
  ASSERT_NE(jump, r.events.end()) << "the test is about the jump change at gamma = 0.8592662";
  EXPECT_NEAR(jump->tau, 0.8592662, 1e-6);
  std::printf("[ measured ] symmetric saddle: jump dU %.1e (U %.1e), dphi %.1e\n", jump->dU,
              r.families[jump->family_before].samples.back().U, jump->dphi);
  EXPECT_GT(r.families[jump->family_after].samples.front().min_eigenvalue, 0.0);
}

// N = 6 disk map of seed 13 (41 x 101 grid), jamming line at P_0 = 1e-7: the state at gamma = 0.125.
// After the change at gamma = 0.14073 the relaxation at fixed pressure stopped on a saddle of the
// true enthalpy: disk 1 pressed between two collinear contacts, unstable across them (lambda
// -1e-7) but blocked within 9e-8 by disk 3. No step of 1e-4 .. 1e-1 lowered the enthalpy, the
// family (disk 1 a rattler) missed P_t by 13 %, and the line stopped there.
Packing collinear_saddle_state() {
  return test::stored_packing(
      1.0, 0x1.7fd566379ac3bp+1, 0x1p-3,
      {0x1.2e7b68a9136c4p+1, 0x1.db5ba68fac567p+0, 0x1.7b247c0756204p+1, 0x1.542ef8f7b4246p+1,
       0x1.98daea21cd5c6p+1, 0x1.d09961cba18dp-2, 0x1.0120288a3d20ap+1, 0x1.6bb6ae452e14cp-1,
       0x1.7707969e5aae4p+0, 0x1.538a05708797ep+1, 0x1.c4a1aa9b2cb07p+1, 0x1.9a9bf03b51056p+0});
}

TEST(Engine, ARelaxationAtPressureBlockedOnASaddleStepsOffIt) {
  const PathResult r = checked_line_path(collinear_saddle_state(), 0.16, "collinear_saddle",
                                         test::check_balance | test::check_location | test::check_classification);
  ASSERT_TRUE(r.completed) << r.message;
  const auto jump = first_jump(r);
  ASSERT_NE(jump, r.events.end()) << "the test is about the jump change after gamma = 0.14073";
  EXPECT_NEAR(jump->tau, 0.14073, 1e-5);
}

// N = 6, R = 2 map of seed 7 (41 x 101 grid), jamming line at P_0 = 1e-7: the state at gamma =
// 0.025. In the step 0.0371 .. 0.0448 a type change's test function falls from 6e-4 to below zero
// across the located bracket; the root finder's last Newton step from there went 0.116 past the
// step, to where the family's smooth continuation has its root, and the event was placed at gamma
// = 0.151. The path skipped that stretch, and its grid samples were solved from gamma = 0.0371
// (the one at 0.1 failed, and the map had no jamming-line state there).
Packing long_root_step_state() {
  return test::stored_circulo_lines(
      2.0, 0x1.0ef325273a29ap+2, 0x1.999999999999ap-6,
      {-0x1.2292b3656588p-3, 0x1.4725cdb7d3905p+0, 0x1.75b5c0127bbf4p+0, 0x1.795cc2b679388p+0,
       0x1.9a1db3f1a9d7dp+0, 0x1.d4f0bc430fd7bp+1, 0x1.aaa2028be1b0cp+1, 0x1.3ae90d91d1daap+1,
       0x1.d4f0bbba5e1b2p+1, 0x1.449cda06f050fp-1, 0x1.a3474997f8809p+1, -0x1.583cbf05439a5p+0,
       0x1.4d3e162e3a733p+1, -0x1.7edf0d40e582fp-1, -0x1.4f4eae98a5719p+1, 0x1.1fb94c7351e2dp+1,
       0x1.5352cb422f72ep-1, -0x1.4f4eaec291cf3p+1});
}

TEST(Engine, AnEventIsLocatedInsideTheStepThatCrossedIt) {
  // The line's own steps (to gamma = 0.06, samples at the grid), and only the first 12 events: from
  // gamma = 0.04189 on the path meets a run of contact closings 1e-6 apart (README "Known
  // limitations"), 762 of them on the whole line.
  EngineOptions o = test::path_options(PathKind::pressure, 1e-7, 0.06, {0.0375, 0.05}, SampleDetail::basic);
  o.max_events = 12;
  const PathResult r = follow_path(long_root_step_state(), o);
  ASSERT_EQ(r.events.size(), 12u) << r.message;
  for (const EventRecord& e : r.events) EXPECT_LT(e.tau, 0.045) << to_string(e.kind) << " past the step that crossed it";
  // The type change of the step 0.0371 .. 0.0448, where its test function crosses.
  const auto tc = std::find_if(r.events.begin(), r.events.end(), [](const EventRecord& e) {
    return e.kind == EventKind::type_change && e.tau > 0.0371;
  });
  ASSERT_NE(tc, r.events.end()) << "the test is about the type change near gamma = 0.0410";
  EXPECT_NEAR(tc->tau, 0.0410085490, 1e-8);
  bool sampled = false;
  for (const FamilyRecord& f : r.families) {
    for (const Sample& s : f.samples) sampled |= std::abs(s.gamma - 0.0375) < 1e-12;
  }
  EXPECT_TRUE(sampled) << "no sample at gamma = 0.0375";
}

/// The events of a jamming-line path at P0 = 1e-7 from a stored state: every state before and
/// after them force balanced with the true energy (the stored-state tests below).
void check_balanced_events(const PathResult& r, const std::string& label) {
  test::EventStats st;
  test::check_events(r, PathKind::pressure, 1e-7, label, st, test::check_balance);
  st.print(label);
}

// N = 6, R = 2 map of seed 3 (21 x 41 grid), its jamming line at P0 = 1e-7: the state after the
// contact_open at gamma = 0.472861. One step of 1e-2 from here crosses 24 test functions, and
// three contacts of the network open and close again inside it: the event the step located
// (a contact_close at 0.477990) was a state with three springs in tension (max |force| 1.4e-7,
// P 9 % above P0), past a contact_open at 0.476956 and a jump at 0.477221 that went unseen.
Packing double_crossing_state() {
  return test::stored_circulo_lines(
      2.0, 0x1.1018d8fd2d4a3p+2, 0x1.e435ba39c2685p-2,
      {0x1.149cbe1d4dea6p+1, 0x1.bcc177150a4e8p-2, 0x1.1212fd9a00091p-1, 0x1.1e4d5e17a4521p+2,
       0x1.098ea185f8673p+1, -0x1.4d9af3b7cdbccp+1, 0x1.725bb5c2b437fp+1, 0x1.0678d8eed32b2p+1,
       0x1.f9c81be59ec0bp+1, 0x1.31b90186ef5eap+2, 0x1.d32c41d5cbba4p+1, -0x1.4d9af83acaebep+1,
       0x1.93df00d6d20f8p-1, 0x1.0403c9c87b6dfp+0, -0x1.4d9af41018471p+1, 0x1.2e98fe0d622f7p-2,
       -0x1.10a129ada9176p+0, -0x1.338b4f333512fp+1});
}

TEST(Engine, AStepWhoseEventStateIsPastAnotherBoundaryIsRetriedShorter) {
  const PathResult r = follow_path(double_crossing_state(),
                                   test::path_options(PathKind::pressure, 1e-7, 0.483, {0.483}, SampleDetail::basic));
  ASSERT_TRUE(r.completed) << r.message;
  ASSERT_GE(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].kind, EventKind::contact_open);
  EXPECT_TRUE(r.events[0].point);
  EXPECT_NEAR(r.events[0].gamma, 0.476956146, 1e-8);
  EXPECT_EQ(r.events[1].kind, EventKind::contact_open);
  EXPECT_FALSE(r.events[1].point);
  EXPECT_NEAR(r.events[1].gamma, 0.477220853, 1e-8);
  check_balanced_events(r, "double_crossing");
}

// N = 6, R = 2 P_end map of seed 10 (41 x 101 grid, the README's P_end ratio), its jamming line at
// P0 = 1e-7: the state after the contact_open at gamma = 0.628052. At 0.628954 another contact
// opens as a jump, and FIRE on the enthalpy relaxes back onto the old network with that pair
// 1e-12 into tension; without the pair the network is unstable (lambda_min -1.3e-7): a saddle of
// the true energy. The line used to follow the tensile family to gamma = 0.6407 (max |force|
// up to 1.9e-8, P 1.2 % above P0).
Packing tensile_start_state() {
  return test::stored_circulo_lines(
      2.0, 0x1.10edbcab1fcbp+2, 0x1.41900bc6d2119p-1,
      {0x1.4cdb29a828c32p+2, 0x1.30df80c727172p+1, -0x1.2363d8979bc9fp+2, 0x1.e10b116540cb6p+1,
       0x1.470776bdf1011p+1, 0x1.83585682704bap-1, 0x1.365a233c6012dp+2, 0x1.0d440a12a18e3p+2,
       -0x1.fff7a0c0ffddfp+0, 0x1.f08722d5affbap+1, 0x1.71805679d3fa2p-1, -0x1.4d9c00d0787d3p+2,
       0x1.156eeeffddc27p+1, 0x1.2465f9a24eb52p+1, 0x1.baef731cac59ep+0, 0x1.c361e762fa963p-1,
       0x1.401daa51061f8p-4, -0x1.053e7d270aa21p+1});
}

TEST(Engine, AJumpThatSettlesOnATensilePairStepsOffTheSaddleWithoutIt) {
  const PathResult r = follow_path(tensile_start_state(),
                                   test::path_options(PathKind::pressure, 1e-7, 0.638, {0.634, 0.638}, SampleDetail::basic));
  ASSERT_TRUE(r.completed) << r.message;
  const auto jump = std::find_if(r.events.begin(), r.events.end(), [](const EventRecord& e) { return !e.point; });
  ASSERT_NE(jump, r.events.end());
  EXPECT_NEAR(jump->gamma, 0.628953, 1e-6);
  // The family after the jump is a new one, not the old network with a pair in tension.
  EXPECT_NE(r.families[jump->family_after].signature, r.families[jump->family_before].signature);
  check_balanced_events(r, "tensile_start");
  // P at P0 to the corrector's tolerance (1e-10 P0 + 2e-15), where the tensile family was 1e-9 .. 1e-7 off.
  for (const FamilyRecord& f : r.families) {
    for (const Sample& s : f.samples) EXPECT_NEAR(s.P, 1e-7, 3e-15) << "sample at gamma " << s.gamma;
  }
}

// N = 6, R = 2 P_end map of seed 6, its jamming line at P0 = 1e-7: the state at the contact_open
// jump of gamma = 0.462707, with a rattler. From here the path meets two jumps that keep the
// network; after the second (0.462708) the family keeps the rattler, and its corrector and the
// pressure restoration moved the backbone with the rattler frozen, which left it overlapping its
// cage: max |force| 5.2e-10 with the true energy (on the map's line, 1.5e-9 and P 8e-4 above P0).
Packing rattler_after_jump_state() {
  return test::stored_circulo_lines(
      2.0, 0x1.0e9cce389e78cp+2, 0x1.d9cff84c3a801p-2,
      {0x1.7e0fe5ae63c47p+2, 0x1.c56dc42542e03p+1, -0x1.cca68d359df82p-1, 0x1.905adf2c2ceb5p+1,
       0x1.1382292a18d87p+2, -0x1.5303ef5b898c5p+1, 0x1.ab6a672adb33fp-2, 0x1.9cff4eccdb917p-1,
       -0x1.5303f22eb3982p+1, 0x1.287ee5084bd74p+2, 0x1.14b9577b90382p+1, -0x1.5303f4e8bc5bap+1,
       0x1.ef786caf728fp+1, 0x1.abc13912667dap+1, 0x1.f8de277438a0fp-2, 0x1.55b16906ef1bbp+1,
       0x1.5cd89fdc99ecfp+0, -0x1.0be92ee6c56b2p+0});
}

TEST(Engine, TheRattlersOfTheFamilyAfterAJumpAreSettledInTheirCage) {
  EngineOptions o = test::path_options(PathKind::pressure, 1e-7, 0.46275, {0.46275}, SampleDetail::basic);
  const PathResult r = follow_path(rattler_after_jump_state(), o);
  ASSERT_TRUE(r.completed) << r.message;
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_FALSE(r.events[1].point);
  EXPECT_NEAR(r.events[1].gamma, 0.462708, 1e-6);
  ASSERT_GT(r.families[r.events[1].family_after].samples.front().rattlers, 0) << "the test is about a family with a rattler";
  check_balanced_events(r, "rattler_after_jump");
}

// N = 6, R = 2 P_end map of seed 14, its jamming line at P0 = 1e-7: the state where a rattler is
// caged (gamma = 0.354943). The caging's network took a pair 1e-9 sigma short of touching, which
// the corrector pulled 1.4e-11 into tension; the caging was recorded as a point change with 5
// terms added and a first state of max |force| 6.4e-12 with the true energy.
Packing tensile_caging_state() {
  return test::stored_circulo_lines(
      2.0, 0x1.1047fcae22bc4p+2, 0x1.6b760eba62b03p-2,
      {0x1.6d0ef705603b5p+1, 0x1.5ec49601cdc71p+1, 0x1.0ccfb26120106p+0, 0x1.1cb7dd7b2478fp+2,
       0x1.b67dd2358637ap+1, -0x1.2d75880e1e705p+1, 0x1.726ed62de23a5p-3, 0x1.5a9a28851d011p-1,
       -0x1.0bb7da29dae5cp+1, 0x1.8a93e5bab23b8p+1, 0x1.3f70a4550f6a9p+2, -0x1.f39951c6722dbp+0,
       0x1.b5367632a2f99p+1, 0x1.4fb0a77b4c435p+0, -0x1.0bb7da2c05f9dp+1, 0x1.545ff37ceec3dp+0,
       0x1.6ea88c0af644ap+1, 0x1.92a8c3536f5fep-1});
}

TEST(Engine, ARattlerCagingThatPullsAPairIntoTensionIsAJump) {
  const PathResult r = follow_path(tensile_caging_state(),
                                   test::path_options(PathKind::pressure, 1e-7, 0.3551, {0.3551}, SampleDetail::basic));
  ASSERT_TRUE(r.completed) << r.message;
  ASSERT_GE(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].kind, EventKind::contact_close);
  EXPECT_NEAR(r.events[0].gamma, 0.354942541, 1e-8);
  EXPECT_FALSE(r.events[0].point);
  check_balanced_events(r, "tensile_caging");
}

// N = 64, R = 1.5, seed 56 of the n64_R15 ensemble: the state re-jammed at P0 = 1e-7 after its
// path unjammed in a jump change at P = 1.12e-6. Compressed on, a contact closes at P = 2.62e-7
// in a jump change; after the relaxation the corrector leaves one pair of the new family (260
// terms) out of contact. Re-derived without it (259 terms), the family's stability matrix does
// not factorise (lambda_min comes back -inf): no unstable mode to step off along, so no saddle.
// Taken for one, the relaxations from it stalled (FIRE with the slides for its 2e6 iterations)
// and the path ended there; the seed used to reach P = 1e-2.
Packing singular_without_pair_state() {
  return test::stored_circulo_lines(
      1.5, 0x1.76f91debd8f96p+3, 0x0p+0,
      {0x1.9812414cb85fcp+3, 0x1.7553fbdf228e5p+1, -0x1.242bc724172f8p+0, 0x1.55ec1569e4746p+3,
       0x1.dc7159e4b6cdep+2, 0x1.2b5ee46cb80bdp-2, 0x1.3b1d44ef4c68fp+1, 0x1.dc2c5ce2a1795p+2,
       0x1.3be186c3c5403p-3, 0x1.3a7a5aee032bfp+1, 0x1.3d875beeabc56p+3, -0x1.62966f909dc1ep+1,
       0x1.a36a2cb85d5f2p+1, 0x1.60b0a17ea17c6p+3, 0x1.234f0a19f09b2p-2, 0x1.ffa6d5bd83d51p-1,
       0x1.3e379b8066e29p+3, -0x1.d1bcf2cfceadap-2, 0x1.273fd6f691151p+2, 0x1.2e2c1746055cp+3,
       -0x1.f07d2ce905ba2p+0, 0x1.f6108fc16f97p+2, 0x1.8f31ea01d75b9p-1, -0x1.4ed24ff9937b2p+1,
       0x1.24941556fef8p+3, 0x1.d77692d1675ecp-2, -0x1.651181ba1b502p+1, 0x1.3ef663620a826p-1,
       0x1.e98a501bde63fp+2, 0x1.dab722ea80a5fp-2, 0x1.a99669cab09cfp+2, 0x1.421b7534a2a11p+3,
       0x1.3ae0f6bc27974p+1, 0x1.48932e7f87cb6p+3, 0x1.96afc8687e194p+1, 0x1.bccdd1a37c3dfp+0,
       0x1.3a196524f55b3p+2, 0x1.4b21d6e9e6ef9p+2, 0x1.323a96f48635ep+1, 0x1.cca26c2558b9bp+2,
       0x1.1e4184f98c887p+3, -0x1.4863a9cad164ap+1, 0x1.2ae8b06d6762dp+3, 0x1.03c16dcacf03bp+3,
       -0x1.134d260126abcp+2, 0x1.b73d9d4f3dad2p+2, -0x1.405863eadd252p-2, 0x1.3b0c4d0975d07p+0,
       0x1.cc90798ed1a96p+1, 0x1.700d41f30881fp+1, -0x1.74a3b6fcf66abp+0, 0x1.d022d1cfdeab7p+1,
       0x1.0da573060915p+3, 0x1.59477a360fe72p+0, 0x1.132a527db3a89p+3, 0x1.25a8b235ddfd7p+2,
       0x1.317ecd59f15d1p+2, 0x1.fe26457b56de5p+1, 0x1.868703edad54cp+3, -0x1.6f8becb1ded98p+0,
       0x1.78f266ab16949p+2, 0x1.2ca1adc21eb63p+3, 0x1.3ae0fa9cf7de7p+1, 0x1.d3f243c5b381ap+0,
       0x1.5298e75b970efp+2, -0x1.fc2975df94f23p-1, 0x1.dbfcf4620dc9bp+1, 0x1.3cde483bf953p+3,
       0x1.16006a224b652p+2, 0x1.9f08705b0196fp+1, 0x1.b41fc693da763p+0, 0x1.62a7a959c8da1p+1,
       0x1.1e313903683b9p+2, 0x1.d5d9bb1ca440dp+0, -0x1.8db284e178bf3p+0, 0x1.01ba4cf239e78p+1,
       0x1.7002e921171b8p+0, 0x1.906fa5e166b1ap+0, 0x1.e7fcf2925031dp+2, 0x1.088f0de69f129p+2,
       0x1.a1bbc1c88a29ep+0, 0x1.6dc4a607672d9p+3, 0x1.347b34474c919p+1, 0x1.813547d11424ap+1,
       0x1.34e9bafb3172ap+3, 0x1.aad7f78426c99p+2, -0x1.1016f0ff2cb6bp+2, 0x1.46fb4d22c604ep+3,
       0x1.1370446307b56p+3, 0x1.fb4a404cef98cp+0, 0x1.7af369e6aa515p+1, 0x1.06437a6a3595ep-1,
       0x1.c120f209a9381p+0, 0x1.e573effa9122ep+2, 0x1.c904df63c8997p+0, -0x1.4ed24f1026929p+1,
       0x1.ce780e4699a2p+0, -0x1.bf08a14a13afep-2, -0x1.b9d59da06628ep+0, 0x1.4222be34cc246p+2,
       0x1.5adc85cb8ac95p+3, -0x1.99b14056f621p-2, 0x1.003be3bb5bd49p+2, 0x1.adb26c1f38a29p+2,
       0x1.13155495df1e9p+1, 0x1.ca4b0730a8cfap+1, 0x1.17758a1643233p+2, 0x1.049eb97ae0176p-2,
       0x1.469d2ef7c1733p+2, 0x1.04186bfb2cb9bp+3, -0x1.6e3b907f2f2fep+1, 0x1.7aaae5510f42dp+2,
       0x1.ef42deb16f99ap+0, -0x1.87255996b72a6p-1, 0x1.9fa4494f896d6p-1, 0x1.2f1a60c0268ep+0,
       0x1.906f9dcbd57b4p+0, 0x1.22d2e8daa0532p-4, -0x1.6d00db4b62a05p-2, -0x1.09d6abbbf3f5ap-1,
       0x1.170d36fc290e6p+3, 0x1.8af664cf55aa9p+1, 0x1.8ee9f5a4e3548p-2, 0x1.29ae021754269p+3,
       0x1.cfada3e55d822p+0, 0x1.8ee9f0802f388p-2, 0x1.afeddfb75f58p+2, 0x1.89be60f8540b1p+1,
       0x1.30565ae74062fp+1, 0x1.1cae310bead07p+3, 0x1.300d21402d4f5p+3, -0x1.60dc7ef961505p+1,
       0x1.391ddc710cd59p+3, 0x1.6456df3dba572p+3, 0x1.6ed0fd6690877p-2, 0x1.5de317f42c6edp+3,
       0x1.3fb0db49d6bf5p+3, -0x1.801484a13a53cp+1, 0x1.611df71f1df05p+3, 0x1.7b9e83b329baap+2,
       -0x1.54f3f108c0b83p+0, 0x1.5fb4ce6d6411fp+2, 0x1.d9decc73fe347p-2, -0x1.c675069f5b67ep-2,
       0x1.66e7b820a8546p+2, 0x1.9d1a68e303fbep+2, -0x1.68ce2f31f712cp+0, 0x1.6b2d83843a154p+3,
       0x1.f311eb29bafb8p+1, -0x1.fc297af44f505p-1, 0x1.f30d91296d6a7p-1, 0x1.9eee8abb2473fp+2,
       -0x1.56c8d368ef4c3p+1, 0x1.3909a60d50fe9p+3, 0x1.395b038450622p+2, 0x1.a1af6061f8043p+0,
       0x1.b68835628bafbp+2, 0x1.d482d001a7a8ep+2, 0x1.fb4a317779982p+0, 0x1.79f31cc92e345p+3,
       0x1.1786235cca659p+3, 0x1.d14f05830a4d6p+1, 0x1.a59c7144513e6p-1, 0x1.2893dda45aa06p+2,
       0x1.131557b0eb4eep+1, 0x1.fd7568a9bcec6p+2, 0x1.5cc21a4b18fd5p+3, 0x1.3d6a0a4d20558p+0,
       0x1.a025dbcaf7e75p+2, 0x1.3d1ebb5c850ecp+2, -0x1.29056134747fdp+1, 0x1.2005e5912a74ep+1,
       0x1.9265d69628d9ap+1, -0x1.242bccca1f63cp+0, 0x1.08b6f79566355p+3, 0x1.805f37cb6e488p+2,
       0x1.a4277eea8509fp+1, 0x1.5a96022c70ba7p+3, 0x1.0ecce9807bdfap+0, -0x1.4c5222c72e0c9p+1,
       0x1.698666c2779cp+1, 0x1.7d65ae7af90dp+2, 0x1.131557e7cfdb1p+1, 0x1.0627f9fc9b5bdp+3,
       0x1.eff28b7ccf7bdp+2, 0x1.fb4a37d3bc161p+0, 0x1.0cedb5722ac0ap+1, 0x1.13271e399e082p+3,
       0x1.3be17553b68fap-3, 0x1.3e50f8527ebcep+2, 0x1.c3901ce3ad5e2p+1, 0x1.d98aff1ecc109p-1});
}

TEST(Engine, AJumpWhoseFamilyWithoutAPairIsSingularIsNoSaddle) {
  EngineOptions o = test::path_options(PathKind::gamma, 0.0, 0.99, {}, SampleDetail::moduli);  // G_affine for the checks
  o.stop_pressure = 3e-7;
  const PathResult r = follow_path(singular_without_pair_state(), o);
  ASSERT_TRUE(r.completed) << r.message;
  ASSERT_EQ(r.events.size(), 1u);
  const EventRecord& e = r.events[0];
  EXPECT_EQ(e.kind, EventKind::contact_close);
  EXPECT_FALSE(e.point);
  EXPECT_NEAR(e.P, 2.6206844e-7, 1e-13);
  EXPECT_NEAR(e.P_after, 6.793743e-7, 1e-13);
  test::EventStats st;
  test::check_events(r, PathKind::gamma, 0.0, "singular_without_pair", st);
  st.print("singular_without_pair");
}

}  // namespace
}  // namespace phigamma
