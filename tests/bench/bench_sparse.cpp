// Issue 6 (large N, informative, not a test): the cost of the continuation's linear algebra per
// operation, dense against sparse, on one packing per N, measured in one run, with their ratio;
// then a short pressure path on the sparse path (steps and events per second).
// Usage: bench_sparse R P [N ...] (defaults: R = 1, P = 1e-4, N = 64 128 256 512). The dense
// operations are timed once each above N = 128 (they take seconds there).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "continuation/engine.hpp"
#include "continuation/frozen_network.hpp"
#include "mechanics/linear_response.hpp"
#include "model/neighbour_list.hpp"
#include "protocols/compression.hpp"
#include "protocols/initial_condition.hpp"

using namespace phigamma;

namespace {

using Clock = std::chrono::steady_clock;

/// Mean wall time [s] of `reps` calls of f.
double time_of(int reps, const std::function<void()>& f) {
  const auto t0 = Clock::now();
  for (int k = 0; k < reps; ++k) f();
  return std::chrono::duration<double>(Clock::now() - t0).count() / reps;
}

struct Timings {
  double family = 0, tangent = 0, correct = 0, response = 0;
};

Timings time_linear_algebra(const Packing& p, LinearAlgebra la, int reps, double P) {
  Timings t;
  FrozenNetwork fam = FrozenNetwork::of_state(p, FrozenNetwork::kForceFreeOverlap, la);
  t.family = time_of(reps, [&] { fam = FrozenNetwork::of_state(p, FrozenNetwork::kForceFreeOverlap, la); });
  Tangent tan;
  t.tangent = time_of(reps, [&] {
    const FrozenEvaluation e = fam.evaluate(p);
    tan = fam.tangent(p, PathKind::pressure, e);
  });
  t.correct = time_of(reps, [&] {
    Packing q = p;
    FrozenNetwork::predict(q, PathKind::pressure, tan, 0.1 * P);
    fam.correct(q, PathKind::pressure, P);
  });
  LinearResponseOptions o;
  o.linear_algebra = la;
  const auto terms = active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), true);
  t.response = time_of(reps, [&] { linear_response(p, terms, fam.floppy(), o); });
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  const double R = argc > 1 ? std::atof(argv[1]) : 1.0;
  const double P = argc > 2 ? std::atof(argv[2]) : 1e-4;
  std::vector<int> sizes;
  for (int a = 3; a < argc; ++a) sizes.push_back(std::atoi(argv[a]));
  if (sizes.empty()) sizes = {64, 128, 256, 512};
  std::printf("# R = %g, P = %g: wall time per operation [ms], dense / sparse, and their ratio\n", R, P);
  std::printf("# family = FrozenNetwork::of_state (rattlers, sliders); tangent = evaluate + tangent +\n"
              "# smallest eigenvalue; correct = Newton after a predicted step; response = linear_response\n");
  std::printf("%5s %6s | %21s | %21s | %21s | %21s\n", "N", "dofs", "family", "tangent", "correct", "response");
  for (int N : sizes) {
    const auto t0 = Clock::now();
    const CompressionResult c = compress_to_pressure(random_initial_condition(N, R, 1), P);
    const double t_jam = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!c.converged) {
      std::printf("%5d: no packing (%s, %.0f s)\n", N, c.message.c_str(), t_jam);
      continue;
    }
    const int dofs = c.packing.n_dof();
    const Timings d = time_linear_algebra(c.packing, LinearAlgebra::dense, N > 128 ? 1 : 3, P);
    const Timings s = time_linear_algebra(c.packing, LinearAlgebra::sparse, 5, P);
    auto cell = [](double a, double b) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%8.1f %7.2f %4.0fx", 1e3 * a, 1e3 * b, a / b);
      return std::string(buf);
    };
    std::printf("%5d %6d | %s | %s | %s | %s   (jammed in %.0f s)\n", N, dofs, cell(d.family, s.family).c_str(),
                cell(d.tangent, s.tangent).c_str(), cell(d.correct, s.correct).c_str(),
                cell(d.response, s.response).c_str(), t_jam);
    // A short pressure path at P on the automatic (= sparse above the limit) path.
    EngineOptions o;
    o.kind = PathKind::pressure;
    o.P_target = P;
    o.tau_end = 0.01;
    o.detail = SampleDetail::moduli;
    o.sample_at = {0.0025, 0.005, 0.0075};
    long iterations = 0;
    const auto t1 = Clock::now();
    o.observer = [&](double, int) {
      ++iterations;
      return std::chrono::duration<double>(Clock::now() - t1).count() < 300;
    };
    const PathResult r = follow_path(c.packing, o);
    const double t_path = std::chrono::duration<double>(Clock::now() - t1).count();
    std::printf("      path gamma 0 -> %.4f at P: %s, %zu events, %ld iterations in %.1f s (%.1f it/s)\n",
                r.final_state.box.gamma, r.completed ? "complete" : r.message.c_str(), r.events.size(), iterations,
                t_path, iterations / t_path);
    std::fflush(stdout);
  }
  return 0;
}
