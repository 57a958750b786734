// Issue 6, acceptance 2: G_f + G_r = G at every recorded pressure, and G_f is continuous across
// every network change (G_r takes the whole jump of G there), on compressions by the engine.
#include <gtest/gtest.h>

#include <cmath>

#include "continuation/continuation_checks.hpp"
#include "ensemble/modulus_split.hpp"

namespace phigamma {
namespace {

class ModulusSplitOnCompressions : public ::testing::TestWithParam<test::SeedsCase> {};

TEST_P(ModulusSplitOnCompressions, FamilyPartIsContinuousAndPartsAddUp) {
  const test::SeedsCase c = GetParam();
  int events = 0, samples = 0;
  double worst_jump = 0;
  for (std::uint64_t seed : c.seeds) {
    const CompressionResult& j = test::jammed(c.N, c.R, c.P, seed);
    ASSERT_TRUE(j.converged) << j.message;
    EngineOptions o = test::path_options(PathKind::gamma, c.P, 0.99, {}, SampleDetail::moduli);
    o.stop_pressure = 1e-2;
    const PathResult r = follow_path(j.packing, o);
    const ModulusSplit s = split_modulus(r);
    ASSERT_FALSE(s.P.empty());
    for (size_t k = 0; k < s.P.size(); ++k) {
      EXPECT_NEAR(s.G_f[k] + s.G_r[k], s.G[k], 1e-14 * std::abs(s.G[k]));
      ++samples;
    }
    // The first family: G_r = 0, G_f = G.
    EXPECT_EQ(s.G_r.front(), 0.0);
    // Across an event, the end sample of the old family and the start sample of the new one.
    size_t k = 0;
    for (size_t f = 0; f < r.families.size(); ++f) {
      size_t n = 0;
      for (const Sample& x : r.families[f].samples) n += std::isfinite(x.G);
      if (f > 0 && r.families[f].start_event >= 0 && n > 0 && k > 0) {
        const EventRecord& ev = r.events[r.families[f].start_event];
        if (ev.point) {  // states continuous: the two samples are the event state on both networks
          const double scale = std::max(std::abs(s.G[k - 1]), std::abs(s.G[k]));
          worst_jump = std::max(worst_jump, std::abs(s.G_f[k] - s.G_f[k - 1]) / scale);
          EXPECT_NEAR(s.G_f[k], s.G_f[k - 1], 1e-9 * scale) << "seed " << seed << " event " << r.families[f].start_event;
          ++events;
        }
      }
      k += n;
    }
  }
  std::printf("[ measured ] %s: %d samples, %d point changes, max |Delta G_f| / G %.1e\n", test::case_label(c.N, c.R, c.P).c_str(),
              samples, events, worst_jump);
  EXPECT_GT(events, 0);
}

INSTANTIATE_TEST_SUITE_P(Issue6, ModulusSplitOnCompressions,
                         ::testing::Values(test::SeedsCase{6, 1.0, 1e-6, {1, 2, 3}},
                                           test::SeedsCase{6, 2.0, 1e-6, {1, 2, 3}}),
                         test::seeds_case_label);

}  // namespace
}  // namespace phigamma
