// Issue 3, item 5 (informative, not a test): <G> at P = 1e-7 over 20 seeds for N = 16, 32, 64 at
// R = 1.5, and the exponent of <G> ~ N^b from a least-squares fit on log-log axes (expected b ~ -1).
// Usage: bench_g_scaling [seeds=20] [R=1.5] [P=1e-7] [fire_cap=2e6]. fire_cap is the FIRE iteration
// limit per relaxation (RelaxOptions::fire.max_iterations, library default 2e6): a few seeds per
// size need millions of FIRE iterations at P = 1e-7 (tens of minutes at N >= 32), and a lower cap
// turns them into reported compression failures. Per-seed lines go to stderr.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "mechanics/linear_response.hpp"
#include "mechanics/rattlers.hpp"
#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "model/terms.hpp"
#include "protocols/compression.hpp"
#include "protocols/initial_condition.hpp"

using namespace phigamma;

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 20;
  const double R = argc > 2 ? std::atof(argv[2]) : 1.5;
  const double P = argc > 3 ? std::atof(argv[3]) : 1e-7;
  CompressionOptions opt;
  if (argc > 4) opt.relax.fire.max_iterations = static_cast<long>(std::atof(argv[4]));
  const std::vector<int> sizes = {16, 32, 64};
  std::vector<double> logN, logG;
  std::printf("| N | packings | <G> | std. error | G < 0 | dropped modes with Xi weight | time [s] |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (int N : sizes) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<double> G;
    int negative = 0, suspicious = 0;
    for (int s = 1; s <= seeds; ++s) {
      const CompressionResult c = compress_to_pressure(random_initial_condition(N, R, s), P, opt);
      if (!c.converged) {
        std::fprintf(stderr, "N=%d seed %d: compression failed: %s\n", N, s, c.message.c_str());
        continue;
      }
      const auto terms = active_terms(c.packing, find_pair_images(c.packing, 0.0, PairSearch::automatic), true);
      const FloppyParticles f = find_floppy_particles(c.packing, terms);
      const LinearResponse lr = linear_response(c.packing, terms, f);
      const bool flagged = lr.xi_on_dropped > 1e-10 * std::abs(lr.d2U_affine(0, 0));
      suspicious += flagged;
      negative += lr.G() < 0;
      G.push_back(lr.G());
      std::fprintf(stderr, "N=%d seed %d: G = %.6e (G_affine %.4e, min eigenvalue %.2e%s)\n", N, s, lr.G(),
                   lr.G_affine(), lr.min_eigenvalue, flagged ? ", a dropped mode carries Xi" : "");
    }
    double mean = 0, var = 0;
    for (double g : G) mean += g;
    mean /= static_cast<double>(G.size());
    for (double g : G) var += (g - mean) * (g - mean);
    const double err = G.size() > 1 ? std::sqrt(var / (G.size() - 1) / G.size()) : 0.0;
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("| %d | %zu | %.4e | %.1e | %d | %d | %.0f |\n", N, G.size(), mean, err, negative,
                suspicious, secs);
    std::fflush(stdout);
    if (mean > 0) {
      logN.push_back(std::log(N));
      logG.push_back(std::log(mean));
    }
  }
  // Least squares ln <G> = a + b ln N.
  const double n = static_cast<double>(logN.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t k = 0; k < logN.size(); ++k) {
    sx += logN[k];
    sy += logG[k];
    sxx += logN[k] * logN[k];
    sxy += logN[k] * logG[k];
  }
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  std::printf("\nR = %.2f, P = %.0e, FIRE cap %ld: fitted exponent <G> ~ N^b, b = %.3f (%zu sizes)\n", R,
              P, opt.relax.fire.max_iterations, b, logN.size());
  return 0;
}
