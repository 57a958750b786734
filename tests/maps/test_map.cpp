// Issue 5 acceptance 2: continuation map vs brute-force map on a coarse grid; continuity of the
// jamming line; every family on the line classified.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "maps/phi_gamma_map.hpp"

namespace phigamma {
namespace {

MapConfig coarse(double R) {
  MapConfig c;
  c.N = 6;
  c.R = R;
  c.seed = 1;
  c.n_gamma = 11;
  c.n_phi = 21;
  c.threads = 2;
  return c;
}

struct Built {
  MapConfig cfg;
  Eigen::VectorXd gamma, phi;
  JammingLine line;
};

Built build_line(double R) {
  Built b;
  b.cfg = coarse(R);
  b.gamma = Eigen::VectorXd::LinSpaced(b.cfg.n_gamma, 0.0, b.cfg.gamma_max);
  b.line = trace_jamming_line(b.cfg, b.gamma);
  b.phi = phi_grid(b.cfg, b.line);
  return b;
}

/// Continuation and brute force agree (P to 1e-6 relative) at every grid point of a column below
/// its first jump change and more than one grid step away from every event of the column. Above
/// a jump the two protocols may relax into different minima (the landing basin depends on where
/// the relaxation starts), so they are not compared there.
void compare_methods(double R, const std::string& brute_force) {
  const Built b = build_line(R);
  ASSERT_TRUE(b.line.path.completed) << b.line.path.message;
  const double dphi = b.phi[1] - b.phi[0];
  int compared = 0, excluded = 0;
  double worst = 0;
  for (int k = 0; k < b.cfg.n_gamma; ++k) {
    MapConfig cc = b.cfg, bf = b.cfg;
    bf.method = brute_force;
    const MapColumn c = compute_column(cc, b.line, k, b.phi);
    const MapColumn f = compute_column(bf, b.line, k, b.phi);
    double first_jump = INFINITY;
    for (const EventRecord& e : c.path.events) {
      if (!e.point) first_jump = std::min(first_jump, e.phi);
    }
    for (int j = 0; j < b.phi.size(); ++j) {
      bool near = b.phi[j] >= first_jump - dphi;
      for (const EventRecord& e : c.path.events) near |= std::abs(e.phi - b.phi[j]) <= dphi;
      if (near || !std::isfinite(c.P[j]) || !std::isfinite(f.P[j])) {
        ++excluded;
        continue;
      }
      ++compared;
      if (c.P[j] == 0.0 || f.P[j] == 0.0) {
        // Unjammed in one: must be unjammed (or at the P0 scale, right at the line) in the other.
        EXPECT_LT(std::max(c.P[j], f.P[j]), 1e3 * b.cfg.P0) << "k " << k << " j " << j;
        continue;
      }
      const double rel = std::abs(c.P[j] - f.P[j]) / f.P[j];
      worst = std::max(worst, rel);
      EXPECT_LT(rel, 1e-6) << "gamma " << b.gamma[k] << " phi " << b.phi[j] << ": continuation " << c.P[j]
                           << ", brute force " << f.P[j];
      EXPECT_EQ(c.signature[j], f.signature[j]) << "gamma " << b.gamma[k] << " phi " << b.phi[j];
    }
  }
  std::printf("[ measured ] R %.1f vs %s: %d grid points compared, %d excluded (near events / above jumps), worst rel %.2e\n",
              R, brute_force.c_str(), compared, excluded, worst);
  EXPECT_GT(compared, b.cfg.n_gamma * b.cfg.n_phi / 4);
}

TEST(Map, ContinuationMatchesBruteForceDisks) { compare_methods(1.0, "brute_force"); }
TEST(Map, ContinuationMatchesBruteForceCirculoLines) { compare_methods(2.0, "brute_force"); }
// The paper's way: FIRE alone (to max |force| < 1e-14) at every grid point.
TEST(Map, ContinuationMatchesFireOnlyBruteForceDisks) { compare_methods(1.0, "brute_force_fire"); }
TEST(Map, ContinuationMatchesFireOnlyBruteForceCirculoLines) { compare_methods(2.0, "brute_force_fire"); }

/// The jamming line is continuous within a family (phi changes by O(grid step * dphi/dgamma))
/// and every discontinuity is at a jump change; every family on the line has a class.
void check_line(double R) {
  const Built b = build_line(R);
  ASSERT_TRUE(b.line.path.completed) << b.line.path.message;
  const PathResult& path = b.line.path;
  for (const FamilyRecord& f : path.families) {
    EXPECT_TRUE(f.klass == "upward" || f.klass == "downward") << "family " << f.id << ": " << f.klass;
  }
  // Along the path: every event's before/after phi differ only at jump changes.
  int jumps = 0;
  for (const EventRecord& e : path.events) {
    if (e.point) {
      EXPECT_LT(std::abs(e.dphi), 1e-9) << "point change at gamma " << e.gamma;
      EXPECT_NEAR(e.gamma_after, e.gamma, 1e-11);  // rattler caging: bracket of locate_tol
    } else {
      ++jumps;
    }
  }
  // Consecutive families join where an event is: family f ends where f + 1 starts in gamma.
  for (std::size_t f = 0; f + 1 < path.families.size(); ++f) {
    const FamilyRecord& a = path.families[f];
    const FamilyRecord& c = path.families[f + 1];
    ASSERT_GE(a.end_event, 0);
    EXPECT_EQ(a.end_event, c.start_event);
    const EventRecord& e = path.events[a.end_event];
    EXPECT_NEAR(a.tau_end, e.gamma, 1e-12);
    EXPECT_NEAR(c.tau_start, e.gamma_after, 1e-5);  // jumps restart jump_offset past the event
  }
  // Within a family, the samples of phi_J(gamma) vary smoothly: second differences small.
  for (const FamilyRecord& f : path.families) {
    for (std::size_t s = 1; s + 1 < f.samples.size(); ++s) {
      const double h1 = f.samples[s].gamma - f.samples[s - 1].gamma, h2 = f.samples[s + 1].gamma - f.samples[s].gamma;
      if (h1 <= 0 || h2 <= 0) continue;
      const double slope1 = (f.samples[s].phi - f.samples[s - 1].phi) / h1;
      const double slope2 = (f.samples[s + 1].phi - f.samples[s].phi) / h2;
      EXPECT_LT(std::abs(slope2 - slope1), 10.0 * (h1 + h2) + 1e-6) << "family " << f.id;
    }
  }
  std::printf("[ measured ] R %.1f: %zu families on the line, %zu events (%d jumps)\n", R, path.families.size(),
              path.events.size(), jumps);
}

// A column the line gave no state to is not computed; the map then says which column and why,
// not an empty reason (its empty path used to mark the map incomplete first, with no message).
TEST(Map, AnIncompleteColumnNamesItselfInTheMapMessage) {
  const MapConfig cfg = coarse(2.0);
  JammingLine line;
  line.path.completed = true;
  line.gamma = {0.0, 0.1};
  line.phi = {std::nan(""), std::nan("")};
  line.family = {-1, -1};
  line.states.assign(2, Packing{});
  const Eigen::VectorXd phi = Eigen::VectorXd::LinSpaced(5, 0.8, 0.84);
  const Eigen::VectorXd gamma = Eigen::Map<const Eigen::VectorXd>(line.gamma.data(), 2);
  std::vector<MapColumn> columns = {compute_column(cfg, line, 0, phi), compute_column(cfg, line, 1, phi)};
  EXPECT_EQ(columns[0].message, "no state on the jamming line at this strain");
  const PhiGammaMap m = assemble_map(cfg, phi, gamma, line, columns);
  EXPECT_FALSE(m.merged.completed);
  EXPECT_EQ(m.merged.message, "column 0: no state on the jamming line at this strain");
}

TEST(Map, JammingLineContinuousExceptAtJumpsDisks) { check_line(1.0); }
TEST(Map, JammingLineContinuousExceptAtJumpsCirculoLines) { check_line(2.0); }

}  // namespace
}  // namespace phigamma
