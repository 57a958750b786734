// Tests of src/continuation/stepper.cpp (issue 4, acceptance 4): the paper-style stepper and the
// exact engine find the same events, with the same point / jump classification, along N = 6 paths
// of disks and circulo-lines, and the stepper places each event within one step of the exact one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "continuation/engine.hpp"
#include "continuation/stepper.hpp"
#include "support/jammed_packings.hpp"

namespace phigamma {
namespace {

constexpr double kStep = 1e-4;  ///< stepper step in tau (the paper's Delta gamma)
// The stepper places an event at its first state with the new network, so the exact event lies in
// (tau_s - step, tau_s] when the old family holds up to it. Before a fold (saddle-node) of the old
// family its basin shrinks and an affine step can leave it early; over one step that still gives
// |tau_s - tau_exact| <= step. The allowance covers the round-off of tau = phi on gamma paths.
constexpr double kTiny = 1e-12;

// The paths are chosen so that the stepper and the engine follow the same branches: up to and
// including the first jump (after a jump the landing basin depends on where the relaxation starts,
// so the two methods may continue in different families), or paths with point changes only. Events
// closer together than one step (which the stepper sees as one network change) are avoided.
struct StepperCase {
  std::string name;
  PathKind kind;
  int N;
  double R;
  double P;  ///< P_t of pressure paths, pressure of the start state otherwise [epsilon/sigma_s^2]
  std::uint64_t seed;
  double span;  ///< tau_end - tau_start (gamma from 0, or phi from the jammed packing's phi)
};

void PrintTo(const StepperCase& c, std::ostream* os) { *os << c.name; }

std::vector<StepperCase> stepper_cases() {
  return {
      // Disks: one jump change (a contact opens and the state leaves its family): the paths end
      // after the first jump.
      {"pressure_disks_seed1", PathKind::pressure, 6, 1.0, 1e-7, 1, 0.12},
      {"pressure_disks_seed2", PathKind::pressure, 6, 1.0, 1e-7, 2, 0.07},
      // Disks: a contact closes (point change). The engine missed these before its contact-close
      // test functions watched pairs within a skin of touching (only touching disks were watched).
      {"phi_disks_seed6", PathKind::phi, 6, 1.0, 1e-3, 6, 0.05},
      {"gamma_disks_seed2", PathKind::gamma, 6, 1.0, 1e-3, 2, 0.02},
      // Circulo-lines: point changes only (contacts open and close, a contact changes type).
      {"pressure_R150_seed3", PathKind::pressure, 6, 1.5, 1e-7, 3, 0.001},
      {"phi_R150_seed2", PathKind::phi, 6, 1.5, 1e-3, 2, 0.022},
      {"gamma_R150_seed1", PathKind::gamma, 6, 1.5, 1e-3, 1, 0.02},
      // Circulo-lines: a contact closes, the family then ends in a fold (instability, a jump) and
      // both methods land in the family whose contact changes type next (point change).
      {"phi_R150_P1em4_seed4", PathKind::phi, 6, 1.5, 1e-4, 4, 0.0195},
  };
}

std::string describe(const EventRecord& e) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s %s at tau %.7f (+%zu -%zu retyped %zu)", to_string(e.kind).c_str(),
                e.point ? "point" : "jump", e.tau, e.added.size(), e.removed.size(), e.retyped.size());
  return buf;
}

class StepperAgainstEngine : public ::testing::TestWithParam<StepperCase> {};

TEST_P(StepperAgainstEngine, FindTheSameEventsWithinOneStep) {
  const StepperCase& c = GetParam();
  const CompressionResult& j = test::jammed(c.N, c.R, c.P, c.seed);
  ASSERT_TRUE(j.converged) << j.message;
  const double tau_end = path_parameter(j.packing, c.kind) + c.span;

  EngineOptions eo;
  eo.kind = c.kind;
  eo.P_target = c.P;
  eo.tau_end = tau_end;
  eo.detail = SampleDetail::basic;
  eo.family_curvature = false;
  const PathResult exact = follow_path(j.packing, eo);
  ASSERT_TRUE(exact.completed) << c.name << ": engine stopped: " << exact.message;

  StepperOptions so;
  so.kind = c.kind;
  so.P_target = c.P;
  so.tau_end = tau_end;
  so.step = kStep;
  so.moduli = false;  // the classification uses U only
  const PathResult stepped = run_stepper(j.packing, so);
  ASSERT_TRUE(stepped.completed) << c.name << ": stepper stopped: " << stepped.message;

  std::printf("[ measured ] %s: engine %zu events (%ld steps), stepper %zu events (%ld steps of %.0e)\n",
              c.name.c_str(), exact.events.size(), exact.steps, stepped.events.size(), stepped.steps, kStep);
  const std::size_t n = std::max(exact.events.size(), stepped.events.size());
  for (std::size_t k = 0; k < n; ++k) {
    std::printf("[ measured ]   %zu: engine %-58s | stepper %s\n", k,
                k < exact.events.size() ? describe(exact.events[k]).c_str() : "-",
                k < stepped.events.size() ? describe(stepped.events[k]).c_str() : "-");
  }
  ASSERT_FALSE(exact.events.empty()) << c.name << ": no events, the path checks nothing";
  ASSERT_EQ(stepped.events.size(), exact.events.size()) << c.name;

  double max_offset = 0;
  for (std::size_t k = 0; k < exact.events.size(); ++k) {
    const EventRecord& e = exact.events[k];
    const EventRecord& s = stepped.events[k];
    const std::string where = c.name + " event " + std::to_string(k) + ": engine " + describe(e) +
                              ", stepper " + describe(s);
    EXPECT_EQ(s.point, e.point) << where;
    if (e.point && s.point) {
      // A point change is one network change seen the same way by both. (Jumps are named
      // differently: the engine after the test function that triggered them, the stepper after the
      // net network difference, so their kinds are not compared.)
      EXPECT_EQ(s.kind, e.kind) << where;
      EXPECT_EQ(s.added.size(), e.added.size()) << where;
      EXPECT_EQ(s.removed.size(), e.removed.size()) << where;
      EXPECT_EQ(s.retyped.size(), e.retyped.size()) << where;
      // The state is continuous, so the old family holds up to the event: it lies in the step.
      EXPECT_LE(e.tau, s.tau + kTiny) << where;
      EXPECT_GE(e.tau, s.tau - kStep - kTiny) << where;
    }
    const double offset = std::abs(s.tau - e.tau);
    max_offset = std::max(max_offset, offset);
    EXPECT_LE(offset, kStep + kTiny) << where;
  }
  std::printf("[ measured ] %s: max |tau_stepper - tau_exact| = %.2e (step %.0e)\n", c.name.c_str(), max_offset,
              kStep);
}

INSTANTIATE_TEST_SUITE_P(Acceptance4, StepperAgainstEngine, ::testing::ValuesIn(stepper_cases()),
                         [](const ::testing::TestParamInfo<StepperCase>& info) { return info.param.name; });

}  // namespace
}  // namespace phigamma
