// Jammed packings for the tests: compressed once per test process and cached by (N, R, P, seed).
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>

#include "mechanics/rattlers.hpp"
#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "model/terms.hpp"
#include "protocols/compression.hpp"
#include "protocols/initial_condition.hpp"

namespace phigamma::test {

/// compress_to_pressure(random_initial_condition(N, R, seed), P) with default options, made once
/// per process. ctest runs every discovered test in its own process, so the cache only helps tests
/// that use a packing several times (or when the binary is run as a whole).
inline const CompressionResult& jammed(int N, double R, double P, std::uint64_t seed) {
  static std::map<std::tuple<int, double, double, std::uint64_t>, CompressionResult> cache;
  const auto key = std::make_tuple(N, R, P, seed);
  auto it = cache.find(key);
  if (it == cache.end()) {
    it = cache.emplace(key, compress_to_pressure(random_initial_condition(N, R, seed), P)).first;
  }
  return it->second;
}

/// Active terms with Hessians from a fresh automatic pair search (the search the library uses).
inline std::vector<Term> active_terms_of(const Packing& p) {
  return active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), true);
}

/// max |dU/dq| component (forces and torques) by a fresh evaluation.
inline double max_residual(const Packing& p) {
  const auto terms = active_terms_of(p);
  if (terms.empty()) return 0.0;
  return gradient(terms, p.n_dof()).cwiseAbs().maxCoeff();
}

/// Readable parameter names "N16_R150_P1e-07" for parametrised tests.
inline std::string case_label(int N, double R, double P) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "N%d_R%d_P%.0e", N, static_cast<int>(R * 100 + 0.5), P);
  std::string s(buf);
  for (char& c : s) {
    if (c == '-') c = 'm';
    if (c == '+') c = 'p';
  }
  return s;
}

/// One jammed packing of a parametrised test, jammed(N, R, P, seed), and its readable name.
struct PackingCase {
  int N;
  double R;
  double P;
  int seed;
};
inline std::string case_label(const PackingCase& c) {
  return case_label(c.N, c.R, c.P) + "_seed" + std::to_string(c.seed);
}

}  // namespace phigamma::test
