// One seed of an ensemble (issue 6): a packing jammed at P_0 (gamma = 0) by the paper protocol,
// compressed quasistatically with the continuation engine up to P_max, and what it gives on the
// ensemble's log-spaced pressure grid.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "continuation/records.hpp"

namespace phigamma {

struct EnsembleConfig {
  std::string name = "ensemble";
  int N = 16;
  double R = 1.0;
  std::uint64_t seed_first = 1;  ///< seeds seed_first .. seed_first + n_seeds - 1
  int n_seeds = 8;
  double P0 = 1e-7;    ///< start pressure [epsilon/sigma_s^2]
  double P_max = 1e-2; ///< end of the compression
  int n_pressures = 26;  ///< log-spaced grid from P0 to P_max (both included)
  double max_step = 1e-2;  ///< largest continuation step in phi
  int threads = 0;         ///< seeds in parallel per process; 0: hardware concurrency
  std::vector<double> pressures() const;
  std::vector<std::uint64_t> seeds() const;
};

/// Class of a family as an integer: +1 upward, -1 downward, 0 undetermined.
int curvature_class(const FamilyRecord& f);

struct SeedResult {
  std::uint64_t seed = 0;
  bool started = false;    ///< the compression to P_0 gave a start packing
  bool completed = false;  ///< the compression reached P_max
  std::string message;     ///< why not ("" if completed)
  double phi0 = 0;         ///< packing fraction of the start packing (NaN if none)
  PathResult path;         ///< families and events (no packings at events)
  /// On the pressure grid, at the first state of the path with |P / P_k - 1| < 1e-4 (the start
  /// packing for P_0); NaN / -1 where the path did not reach P_k. G_f and G_r as in
  /// split_modulus; eta, klass and family are those of the family holding that state.
  std::vector<double> G, G_nonaffine, G_f, G_r, eta, eta_nonaffine;
  std::vector<int> family, klass;
};

/// Run one seed. Never throws on physics failures (see started / completed / message).
SeedResult run_seed(const EnsembleConfig& cfg, std::uint64_t seed);

/// Fill the grid arrays of r from r.path (run_seed does this; also used after reading a file).
void sample_on_grid(SeedResult& r, const std::vector<double>& pressures);

}  // namespace phigamma
