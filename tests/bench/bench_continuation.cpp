// Issue 4, acceptance 7 (informative, not a test): continuation steps per second and cost per
// located event for N = 6, 16, 64 (disks and R = 1.5), and the speed of the exact engine against
// the paper-style stepper along the same N = 6 paths.
// Usage: bench_continuation [P=1e-4] [budget_s=60] [seed=1]. P is the fixed pressure of the scaling
// paths [epsilon/sigma_s^2]; budget_s caps the wall time of each engine or stepper run (a run that
// hits it is reported with the gamma it reached; its rates are per step and per event done).
//
// The engine's time is split with its observer, which it calls once per iteration of its main loop:
// an iteration that adds an event is event time (bracketing, GSL root finding, resolution of the
// change: point-change test or jump relaxation), every other iteration is one step attempt
// (predictor, Newton corrector, test functions; rejected attempts included).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "continuation/engine.hpp"
#include "continuation/stepper.hpp"
#include "protocols/compression.hpp"
#include "protocols/initial_condition.hpp"

using namespace phigamma;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

/// Wall time per loop iteration, from the observer calls, and the budget stop.
struct IterationClock {
  explicit IterationClock(double budget_s) : budget(budget_s), start(Clock::now()), last(start) {}
  double budget;
  Clock::time_point start, last;
  bool first = true;
  int last_events = 0;
  double setup = 0, plain = 0, event = 0, event_max = 0;  ///< [s]
  long plain_iterations = 0;
  bool tick(int events) {
    const Clock::time_point now = Clock::now();
    const double dt = seconds_between(last, now);
    if (first) {
      setup = dt;  // start relaxation (and P_t) before the first iteration
      first = false;
    } else if (events > last_events) {
      event += dt;
      event_max = std::max(event_max, dt);
    } else {
      plain += dt;
      ++plain_iterations;
    }
    last = now;
    last_events = events;
    return seconds_between(start, now) < budget;
  }
  double total() const { return seconds_between(start, last); }
};

struct Run {
  double seconds = 0, setup = 0, plain = 0, event = 0, event_max = 0;
  long steps = 0, rejected = 0, plain_iterations = 0;
  int events = 0, point = 0;
  double tau_reached = 0;
  bool completed = false;
  std::string message;
};

Run summarise(const PathResult& r, const IterationClock& c, PathKind kind) {
  Run out;
  out.seconds = c.total();
  out.setup = c.setup;
  out.plain = c.plain;
  out.event = c.event;
  out.event_max = c.event_max;
  out.plain_iterations = c.plain_iterations;
  out.steps = r.steps;
  out.rejected = r.rejected_steps;
  out.events = static_cast<int>(r.events.size());
  for (const EventRecord& e : r.events) out.point += e.point;
  out.tau_reached = path_parameter(r.final_state, kind);
  out.completed = r.completed;
  out.message = r.message;
  return out;
}

Run run_engine(const Packing& start, PathKind kind, double P, double tau_end, double budget) {
  EngineOptions o;
  o.kind = kind;
  o.P_target = P;
  o.tau_end = tau_end;
  // The continuation itself: samples only at family ends, no stencils.
  o.detail = SampleDetail::basic;
  o.family_curvature = false;
  auto clock = std::make_shared<IterationClock>(budget);
  o.observer = [clock](double, int events) { return clock->tick(events); };
  const PathResult r = follow_path(start, o);
  clock->tick(static_cast<int>(r.events.size()));  // the last iteration
  return summarise(r, *clock, kind);
}

Run run_stepper_timed(const Packing& start, PathKind kind, double P, double tau_end, double budget) {
  StepperOptions o;
  o.kind = kind;
  o.P_target = P;
  o.tau_end = tau_end;
  o.step = 1e-4;
  o.moduli = false;  // as the engine's basic samples: no linear response per step
  auto clock = std::make_shared<IterationClock>(budget);
  o.observer = [clock](double, int events) { return clock->tick(events); };
  const PathResult r = run_stepper(start, o);
  clock->tick(static_cast<int>(r.events.size()));
  return summarise(r, *clock, kind);
}

std::string status(const Run& r) {
  if (r.completed) return "done";
  char buf[64];
  std::snprintf(buf, sizeof buf, "stopped at %.4f", r.tau_reached);
  return std::string(buf) + (r.message == "stopped by the observer" ? " (budget)" : " (" + r.message + ")");
}

double ratio(double a, double b) { return b > 0 ? a / b : std::nan(""); }

}  // namespace

int main(int argc, char** argv) {
  const double P = argc > 1 ? std::atof(argv[1]) : 1e-4;
  const double budget = argc > 2 ? std::atof(argv[2]) : 60.0;
  const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;

  // ---- Scaling with N: pressure paths at P_t = P from the jammed packing, gamma from 0.
  std::printf("Pressure paths at P_t = %.0e, seed %llu, budget %.0f s per run. Engine: SampleDetail::basic, "
              "no family curvature, max_step 1e-2; stepper: step 1e-4, no moduli.\n"
              "engine step/s: step attempts (accepted + rejected) per second of stepping time; s/event: "
              "time of the iterations that located and resolved an event, per event (and the longest); "
              "total/event: whole run per event. The budget is checked between iterations, so one long "
              "event can overrun it.\n\n",
              P, static_cast<unsigned long long>(seed), budget);
  std::printf("| N | R | jam [s] | engine: gamma | steps (rej.) | step/s | events (point) | s/event (max) | "
              "total [s] | total/event [s] | status | stepper: gamma | steps | step/s | events | "
              "total/event [s] | status |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  struct Size {
    int N;
    double gamma_end, stepper_gamma_end;
  };
  for (const Size sz : {Size{6, 0.1, 0.02}, Size{16, 0.05, 0.01}, Size{64, 0.02, 0.005}}) {
    for (double R : {1.0, 1.5}) {
      const Clock::time_point t0 = Clock::now();
      const CompressionResult c = compress_to_pressure(random_initial_condition(sz.N, R, seed), P);
      const double t_jam = seconds_between(t0, Clock::now());
      if (!c.converged) {
        std::printf("| %d | %.1f | %.1f | compression failed: %s |\n", sz.N, R, t_jam, c.message.c_str());
        std::fflush(stdout);
        continue;
      }
      const Run e = run_engine(c.packing, PathKind::pressure, P, sz.gamma_end, budget);
      const Run s = run_stepper_timed(c.packing, PathKind::pressure, P, sz.stepper_gamma_end, budget);
      std::printf("| %d | %.1f | %.1f | 0-%.3f | %ld (%ld) | %.1f | %d (%d) | %.3g (%.3g) | %.2f | %.3g | %s "
                  "| 0-%.3f | %ld | %.2f | %d | %.3g | %s |\n",
                  sz.N, R, t_jam, sz.gamma_end, e.steps, e.rejected,
                  e.steps + e.rejected > 0 ? ratio(e.plain_iterations, e.plain) : std::nan(""), e.events, e.point,
                  ratio(e.event, e.events), e.event_max, e.seconds, ratio(e.seconds, e.events), status(e).c_str(),
                  sz.stepper_gamma_end, s.steps, ratio(s.steps, s.seconds), s.events, ratio(s.seconds, s.events),
                  status(s).c_str());
      std::fflush(stdout);
    }
  }

  // ---- Engine against stepper along the same N = 6 paths (those of tests/continuation/
  // test_stepper.cpp, plus one at P_t = 1e-4): wall time of the whole path, stepper / engine.
  struct Same {
    const char* name;
    PathKind kind;
    double R, P;
    std::uint64_t seed;
    double span;
  };
  std::printf("\nEngine against stepper (step 1e-4) along the same N = 6 path (wall time of the whole path, "
              "start relaxation included):\n\n");
  std::printf("| path | R | P | range | engine [s] | events | stepper [s] | steps | events | stepper / engine |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Same& p : {Same{"pressure", PathKind::pressure, 1.0, 1e-7, 1, 0.12},
                        Same{"pressure", PathKind::pressure, 1.0, 1e-7, 2, 0.07},
                        Same{"pressure", PathKind::pressure, 1.0, 1e-4, 2, 0.1},
                        Same{"pressure", PathKind::pressure, 1.5, 1e-7, 3, 0.001},
                        Same{"fixed phi", PathKind::phi, 1.0, 1e-3, 6, 0.05},
                        Same{"fixed phi", PathKind::phi, 1.5, 1e-3, 2, 0.022},
                        Same{"fixed gamma", PathKind::gamma, 1.0, 1e-3, 2, 0.02},
                        Same{"fixed gamma", PathKind::gamma, 1.5, 1e-3, 1, 0.02}}) {
    const CompressionResult c = compress_to_pressure(random_initial_condition(6, p.R, p.seed), p.P);
    if (!c.converged) {
      std::printf("| %s seed %llu | %.1f | %.0e | compression failed: %s |\n", p.name,
                  static_cast<unsigned long long>(p.seed), p.R, p.P, c.message.c_str());
      continue;
    }
    const double t0 = path_parameter(c.packing, p.kind), t1 = t0 + p.span;
    const Run e = run_engine(c.packing, p.kind, p.P, t1, budget);
    const Run s = run_stepper_timed(c.packing, p.kind, p.P, t1, budget);
    std::printf("| %s seed %llu | %.1f | %.0e | %s %.4f-%.4f | %.4f | %d | %.3f%s | %ld | %d | %.0f |\n", p.name,
                static_cast<unsigned long long>(p.seed), p.R, p.P, p.kind == PathKind::gamma ? "phi" : "gamma", t0,
                t1, e.seconds, e.events, s.seconds, s.completed ? "" : " (not completed)", s.steps, s.events,
                ratio(s.seconds, e.seconds));
    std::fflush(stdout);
  }
  return 0;
}
