// Checks shared by the default and slow compression tests (issue 2, acceptance 5 and 6).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "mechanics/modes.hpp"
#include "mechanics/rattlers.hpp"
#include "model/crossings.hpp"
#include "model/stress.hpp"
#include "support/jammed_packings.hpp"

namespace phigamma::test {

/// Acceptance 5: the packing returned for target P_t is at |P - P_t| / P_t < 1e-5 and at round-off
/// force and torque balance, measured by a fresh evaluation, and has no crossed cores.
inline void expect_valid_compression(int N, double R, double P_t, std::uint64_t seed) {
  const CompressionResult& c = jammed(N, R, P_t, seed);
  ASSERT_TRUE(c.converged) << c.message;
  const Packing& p = c.packing;
  EXPECT_EQ(c.target, P_t);
  const auto terms = active_terms_of(p);
  const double P = pressure(terms, p.box);
  const double rel = std::abs(P - P_t) / P_t;
  EXPECT_LT(rel, 1e-5);
  EXPECT_NEAR(c.pressure, P, 1e-12 * P);  // the reported pressure is that of the packing
  const Eigen::VectorXd g = gradient(terms, p.n_dof());
  double max_force = 0, max_torque = 0;
  for (int i = 0; i < p.N(); ++i) {
    max_force = std::max({max_force, std::abs(g[p.dof_x(i)]), std::abs(g[p.dof_y(i)])});
    if (p.dof_theta(i) >= 0) max_torque = std::max(max_torque, std::abs(g[p.dof_theta(i)]));
  }
  EXPECT_LT(max_force, 1e-13);
  EXPECT_LT(max_torque, 1e-13);
  EXPECT_LT(c.max_force, 1e-13);
  EXPECT_EQ(crossed_segment_pairs(p), 0);
  EXPECT_GT(packing_fraction(p), 0.5);
  std::printf("[ measured ] compression N=%d R=%.1f P_t=%.0e seed %d: phi %.6f |P-P_t|/P_t %.2e "
              "max force %.2e max torque %.2e, %ld steps (%ld halvings), FIRE %ld, Newton %ld\n",
              N, R, P_t, static_cast<int>(seed), packing_fraction(p), rel, max_force, max_torque,
              c.steps, c.halvings, c.fire_iterations, c.newton_iterations);
}

/// Acceptance 6: disk packings at P_t = 1e-7 are isostatic after rattler removal,
/// N_c = 2 N' - 1 with N' = N - N_r, for at least 90% of `seeds` seeds.
inline void expect_disks_isostatic(int N, int seeds) {
  int isostatic = 0, converged = 0;
  std::map<int, int> excess;  // N_c - (2 N' - 1) -> count
  for (int s = 1; s <= seeds; ++s) {
    const CompressionResult& c = jammed(N, 1.0, 1e-7, s);
    EXPECT_TRUE(c.converged) << "seed " << s << ": " << c.message;
    if (!c.converged) continue;
    ++converged;
    const auto terms = active_terms_of(c.packing);
    const FloppyParticles f = find_floppy_particles(c.packing, terms);
    const IsostaticCount count = isostatic_count(c.packing, terms, f);
    const int expected = 2 * (N - f.n_rattlers) - 1;
    EXPECT_EQ(f.n_sliders, 0);
    EXPECT_EQ(count.quartic_modes, 0);  // disks have no quartic modes
    ++excess[count.contacts - expected];
    if (count.contacts == expected) ++isostatic;
  }
  const double fraction = isostatic / double(seeds);
  std::printf("[ measured ] disks N=%d P_t=1e-7: isostatic %d/%d = %.2f (converged %d);", N,
              isostatic, seeds, fraction, converged);
  for (auto [e, k] : excess) std::printf(" N_c-(2N'-1)=%d: %d;", e, k);
  std::printf("\n");
  EXPECT_GE(fraction, 0.9);
}

}  // namespace phigamma::test
