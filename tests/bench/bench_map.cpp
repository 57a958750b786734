// Issue 5, acceptance 4 (informative, not a test): time of the default N = 6 map on one core and
// its ratio to the brute-force modes (affine step + FIRE at every grid point, with and without a
// Newton polish) on the same grid, measured in one run. No checkpoints or files: the time is the computation only.
// Usage: bench_map [CONFIG=maps/n6_circulo_R2.json] [brute_stride=20] [fire_stride=100]. Brute
// force ("brute_force": FIRE + Newton; "brute_force_fire": FIRE alone, the paper's way) is timed on
// every brute_stride-th / fire_stride-th column; the full-grid brute-force time is that subset's
// per-column time times the number of columns (stride 1 times the whole grid), and the
// continuation is also reported on the same subset.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "io/map_io.hpp"
#include "maps/phi_gamma_map.hpp"
#include "minimize/fire.hpp"

using namespace phigamma;

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : "maps/n6_circulo_R2.json";
  const int stride = argc > 2 ? std::atoi(argv[2]) : 20;
  const int fire_stride = argc > 3 ? std::atoi(argv[3]) : 100;
  MapConfig cfg;
  try {
    cfg = read_map_config(path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  if (stride < 1 || fire_stride < 1) {
    std::fprintf(stderr, "error: brute_stride and fire_stride must be >= 1\n");
    return 1;
  }
  const Eigen::VectorXd gamma = Eigen::VectorXd::LinSpaced(cfg.n_gamma, 0.0, cfg.gamma_max);
  const FireWork w0 = fire_work();
  const Clock::time_point t0 = Clock::now();
  const JammingLine line = trace_jamming_line(cfg, gamma, {});
  const double t_line = since(t0);
  const FireWork w_line = fire_work();
  const Eigen::VectorXd phi = phi_grid(cfg, line);

  // Continuation, every column, one thread.
  cfg.method = "continuation";
  std::vector<double> t_col(cfg.n_gamma, 0.0);
  const Clock::time_point t1 = Clock::now();
  for (int k = 0; k < cfg.n_gamma; ++k) {
    const Clock::time_point tk = Clock::now();
    compute_column(cfg, line, k, phi);
    t_col[k] = since(tk);
  }
  const double t_cont = t_line + since(t1);
  const FireWork w_cont = fire_work();

  // Brute force on subsets: FIRE + Newton on every stride-th column, FIRE alone (the paper's
  // way, much slower) on every (fire_stride)-th.
  const double t_line_cont = t_cont;
  std::printf("map %s: N = %d, R = %g, %d x %d grid, one thread\n", cfg.name.c_str(), cfg.N, cfg.R, cfg.n_gamma,
              cfg.n_phi);
  std::printf("  continuation: %.2f s (jamming line %.2f s, columns %.2f s)\n", t_cont, t_line, t_cont - t_line);
  // The FIRE relaxations inside the continuation (the first compression, and the relaxations and
  // re-jammings after jump changes, done the paper's way): time no other speed-up removes.
  const double t_fire = w_cont.seconds - w0.seconds;
  std::printf("  FIRE inside the continuation map: %.2f s (jamming line %.2f s, columns %.2f s; %ld calls, %ld "
              "iterations)\n",
              t_fire, w_line.seconds - w0.seconds, w_cont.seconds - w_line.seconds, w_cont.calls - w0.calls,
              w_cont.iterations - w0.iterations);
  for (const auto& [method, every] : {std::pair<std::string, int>{"brute_force", stride}, {"brute_force_fire", fire_stride}}) {
    cfg.method = method;
    double t_brute_subset = 0, t_cont_subset = 0;
    int n_subset = 0;
    const FireWork wb0 = fire_work();
    for (int k = 0; k < cfg.n_gamma; k += every) {
      const Clock::time_point tk = Clock::now();
      compute_column(cfg, line, k, phi);
      t_brute_subset += since(tk);
      t_cont_subset += t_col[k];
      ++n_subset;
      std::fprintf(stderr, "\r%s: %d columns, %.1f s", method.c_str(), n_subset, t_brute_subset);
    }
    std::fprintf(stderr, "\n");
    const FireWork wb1 = fire_work();
    const double t_brute = t_brute_subset / n_subset * cfg.n_gamma;
    std::printf("  %s on %d columns (every %d-th): %.2f s; continuation on the same columns: %.2f s (ratio %.1f)\n",
                method.c_str(), n_subset, every, t_brute_subset, t_cont_subset, t_brute_subset / t_cont_subset);
    std::printf("  %s, whole grid%s: %.1f s; ratio to the continuation map (jamming line included): %.1f\n",
                method.c_str(), every > 1 ? " (per-column time of the subset x columns)" : "", t_brute,
                t_brute / t_line_cont);
    std::printf("  %s: FIRE %.2f s of %.2f s on its columns (%ld iterations)\n", method.c_str(),
                wb1.seconds - wb0.seconds, t_brute_subset, wb1.iterations - wb0.iterations);
    if (method == "brute_force_fire") {
      // Issue 5's target, in the time it leaves the continuation map.
      std::printf("  50x the FIRE brute force leaves the continuation map %.2f s; its jamming line alone took %.2f s, "
                  "its columns %.2f s\n",
                  t_brute / 50.0, t_line, t_cont - t_line);
      std::printf("  with its FIRE relaxations as they are, the continuation map cannot be more than %.1f x faster "
                  "than the FIRE brute force, whatever the rest costs\n",
                  t_brute / t_fire);
    }
  }
  return 0;
}
