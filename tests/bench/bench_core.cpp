// Core benchmarks (issue 2, acceptance 7): energy + gradient evaluations per second, time to a
// packing at P_t = 1e-4, and FIRE versus Newton iterations to the same residual.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <map>
#include <utility>

#include "minimize/fire.hpp"
#include "minimize/newton.hpp"
#include "minimize/packing_objective.hpp"
#include "model/affine.hpp"
#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "model/terms.hpp"
#include "protocols/compression.hpp"
#include "protocols/initial_condition.hpp"

namespace phigamma {
namespace {

constexpr double kTarget = 1e-4;

/// Packings at P_t = 1e-4 (seed 1), made by BM_TimeToPacking and reused by the others.
std::map<std::pair<int, int>, CompressionResult>& packings() {
  static std::map<std::pair<int, int>, CompressionResult> cache;
  return cache;
}

const CompressionResult& packing(int N, int R) {
  auto& cache = packings();
  auto it = cache.find({N, R});
  if (it == cache.end()) {
    it = cache.emplace(std::make_pair(N, R), compress_to_pressure(random_initial_condition(N, R, 1), kTarget))
             .first;
  }
  return it->second;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Time to a packing: random sequential addition + compress_to_pressure to 1e-4.
void BM_TimeToPacking(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0)), R = static_cast<int>(state.range(1));
  CompressionResult r;
  for (auto _ : state) {
    r = compress_to_pressure(random_initial_condition(N, R, 1), kTarget);
    benchmark::DoNotOptimize(r.pressure);
  }
  packings()[{N, R}] = r;
  state.counters["converged"] = r.converged;
  state.counters["steps"] = static_cast<double>(r.steps);
  state.counters["fire_it"] = static_cast<double>(r.fire_iterations);
  state.counters["newton_it"] = static_cast<double>(r.newton_iterations);
  state.counters["phi"] = packing_fraction(r.packing);
}

/// One energy + gradient evaluation (active_terms with a Verlet list, then gradient) on the jammed
/// packing; the list is built once, as during a minimisation.
void BM_EnergyGradient(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0)), R = static_cast<int>(state.range(1));
  const Packing& p = packing(N, R).packing;
  NeighbourList nl;
  nl.pairs(p);
  double U = 0;
  for (auto _ : state) {
    const auto terms = active_terms(p, nl.pairs(p), false);
    const Eigen::VectorXd g = gradient(terms, p.n_dof());
    U = energy(terms);
    benchmark::DoNotOptimize(g.data());
    benchmark::DoNotOptimize(U);
  }
  state.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
  state.counters["terms"] = static_cast<double>(active_terms(p, nl.pairs(p), false).size());
}

/// FIRE and Newton from the same FIRE-prerelaxed state (the jammed packing compressed by one step
/// Delta phi / phi = 2e-3 and relaxed by FIRE to 1e-4 of the mean contact force, the relax()
/// hand-over) down to max |grad U| < 1e-13.
void BM_FireVsNewton(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0)), R = static_cast<int>(state.range(1));
  Packing start = packing(N, R).packing;
  scale_to_phi(start, packing_fraction(start) * (1 + 2e-3));
  {
    NeighbourList nl;
    const auto terms = active_terms(start, nl.pairs(start), false);
    double mean = 0;
    for (const Term& t : terms) mean += std::abs(t.dV);
    FireOptions fo;
    fo.force_tol = 1e-4 * mean / static_cast<double>(terms.size());
    fire_minimize(gradient_objective(start, nl), start.q, inverse_masses(start), fo);
  }
  FireResult fr;
  NewtonResult nr;
  double t_fire = 0, t_newton = 0;
  for (auto _ : state) {
    Eigen::VectorXd q = start.q;
    NeighbourList nl;
    FireOptions fo;
    fo.force_tol = 1e-13;
    auto t0 = std::chrono::steady_clock::now();
    fr = fire_minimize(gradient_objective(start, nl), q, inverse_masses(start), fo);
    t_fire = seconds_since(t0);
    q = start.q;
    NeighbourList nl2;
    NewtonOptions no;
    no.force_tol = 1e-13;
    t0 = std::chrono::steady_clock::now();
    nr = newton_minimize(hessian_objective(start, nl2), q, no);
    t_newton = seconds_since(t0);
  }
  state.counters["fire_it"] = static_cast<double>(fr.iterations);
  state.counters["fire_conv"] = fr.converged;
  state.counters["fire_res"] = fr.max_force;
  state.counters["fire_s"] = t_fire;
  state.counters["newton_it"] = nr.iterations;
  state.counters["newton_conv"] = nr.converged;
  state.counters["newton_res"] = nr.max_force;
  state.counters["newton_s"] = t_newton;
}

void sizes(benchmark::internal::Benchmark* b) {
  for (int N : {16, 64, 256})
    for (int R : {1, 2}) b->Args({N, R});
  b->ArgNames({"N", "R"});
}

BENCHMARK(BM_TimeToPacking)->Apply(sizes)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_EnergyGradient)->Apply(sizes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FireVsNewton)->Apply(sizes)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace phigamma

BENCHMARK_MAIN();
