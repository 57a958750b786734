// Checks shared by the default and slow tests of src/mechanics/modes.cpp (issue 3, acceptance 3, 4).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "mechanics/linear_response.hpp"
#include "mechanics/modes.hpp"
#include "mechanics/rattlers.hpp"
#include "support/jammed_packings.hpp"

namespace phigamma::test {

struct StabilityTally {
  int packings = 0, negative_G = 0;
  double worst_nonaffine = 1e300;  ///< min over packings of G_nonaffine / G_affine
  double smallest_eigenvalue = 1e300;
  double worst_xi_on_dropped = 0;  ///< max of LinearResponse::xi_on_dropped / |d2U_affine(0, 0)|
};

/// Acceptance 3 on one packing: G_nonaffine >= 0 up to round-off and every non-trivial eigenvalue
/// of the non-rattler Hessian > 0; G < 0 is counted, not failed.
inline void check_stability(const Packing& p, StabilityTally& t) {
  const auto terms = active_terms_of(p);
  const FloppyParticles f = find_floppy_particles(p, terms);
  const LinearResponse lr = linear_response(p, terms, f);
  EXPECT_GE(lr.G_nonaffine(), -1e-12 * lr.G_affine());
  EXPECT_GT(lr.min_eigenvalue, 0.0);
  // Xi on the dropped modes (MODEL.md 8: ~1e-14) is recorded here and asserted in
  // test_linear_response.cpp (LinearResponse.KeepsSoftQuarticModesAtLowPressure).
  t.worst_xi_on_dropped = std::max(t.worst_xi_on_dropped, lr.xi_on_dropped / std::abs(lr.d2U_affine(0, 0)));
  ++t.packings;
  t.negative_G += lr.G() < 0;
  t.worst_nonaffine = std::min(t.worst_nonaffine, lr.G_nonaffine() / lr.G_affine());
  t.smallest_eigenvalue = std::min(t.smallest_eigenvalue, lr.min_eigenvalue);
}

/// Acceptance 4 (and 3 on the same packings): at P_t = 1e-7, N_c = N_c^0 - N_q for >= 90% of the
/// seeds whose compression converged; at most 10% of the compressions may fail (compression is
/// tested in tests/protocols; both numbers are printed).
inline void check_counting_ensemble(int N, double R, int seeds) {
  int isostatic = 0, failed = 0;
  std::map<int, int> nq, ns, nr;
  StabilityTally st;
  for (int s = 1; s <= seeds; ++s) {
    const CompressionResult& c = jammed(N, R, 1e-7, s);
    if (!c.converged) {
      std::printf("[ measured ] N=%d R=%.1f P=1e-7 seed %d: compression failed (%s)\n", N, R, s,
                  c.message.c_str());
      ++failed;
      continue;
    }
    SCOPED_TRACE("seed " + std::to_string(s));
    const auto terms = active_terms_of(c.packing);
    const FloppyParticles f = find_floppy_particles(c.packing, terms);
    const IsostaticCount k = isostatic_count(c.packing, terms, f);
    // N_c^0 = d_f N' - d + 1 with N' = N - N_r - N_s / 3 (d_f N' = d_f (N - N_r) - N_s for rods).
    const int d_f = c.packing.dof_per_particle();
    EXPECT_EQ(k.n_c0, d_f * (N - k.rattlers) - k.sliders - 1);
    EXPECT_EQ(k.expected, k.n_c0 - k.quartic_modes);
    EXPECT_GE(k.quartic_modes, 0);
    if (R == 1.0) EXPECT_EQ(k.quartic_modes, 0);
    isostatic += k.is_isostatic();
    if (!k.is_isostatic()) {
      std::printf("[ measured ] N=%d R=%.1f seed %d not isostatic: N_c %d, N_c^0 %d, N_q %d, N_r %d, "
                  "N_s %d, extra zero modes %d\n",
                  N, R, s, k.contacts, k.n_c0, k.quartic_modes, k.rattlers, k.sliders,
                  f.extra_zero_modes);
    }
    ++nq[k.quartic_modes];
    ++ns[k.sliders];
    ++nr[k.rattlers];
    check_stability(c.packing, st);
  }
  const int converged = seeds - failed;
  const double fraction = isostatic / double(converged);
  std::printf("[ measured ] counting N=%d R=%.1f P=1e-7: isostatic %d/%d converged = %.2f (%d/%d of all "
              "seeds; compression failures %d); G < 0 in %d/%d; min G_na/G_a %.3e; min eigenvalue "
              "%.3e; max xi_on_dropped/|d2U_a| %.1e\n",
              N, R, isostatic, converged, fraction, isostatic, seeds, failed, st.negative_G, st.packings,
              st.worst_nonaffine, st.smallest_eigenvalue, st.worst_xi_on_dropped);
  auto print = [](const char* name, const std::map<int, int>& m) {
    std::printf("[ measured ]   %s distribution:", name);
    for (auto [v, n] : m) std::printf(" %d:%d", v, n);
    std::printf("\n");
  };
  print("N_q", nq);
  print("N_s", ns);
  print("N_r", nr);
  EXPECT_GE(fraction, 0.9);
  EXPECT_LE(10 * failed, seeds);
}

}  // namespace phigamma::test
