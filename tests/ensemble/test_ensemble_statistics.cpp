// Issue 6: the grid values of one seed (sample_on_grid) and the ensemble statistics on synthetic
// seeds whose answers are known: means, fractions, the jump window, and the scaling fit of <G>.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/scaling_fit.hpp"
#include "ensemble/ensemble_statistics.hpp"
#include "ensemble/modulus_split.hpp"
#include "protocols/compression.hpp"

namespace phigamma {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Sample sample(double P, double G) {
  Sample s;
  s.P = P;
  s.G = G;
  s.G_nonaffine = -0.5 * G;
  return s;
}

/// Two families joined by a point change at P = 3e-6 with Delta G = +0.5, then a jump change at
/// P = 2e-3 (P drops to 1e-3) with Delta G = -0.25. G = G0 + eta P on each family.
PathResult two_event_path() {
  PathResult r;
  FamilyRecord a, b, c;
  a.id = 0;
  a.klass = "upward";
  a.G0 = 1.0;
  a.eta = 100.0;
  a.eta_na = -1.0;
  for (double P : {1e-7 * (1 + 5e-6), 1e-6, 3e-6}) a.samples.push_back(sample(P, 1.0 + 100 * P));
  a.end_event = 0;
  b.id = 1;
  b.klass = "downward";
  b.start_event = 0;
  b.end_event = 1;
  b.G0 = 1.5;
  b.eta = -10.0;
  for (double P : {3e-6, 1e-5, 1e-4, 1e-3, 2e-3}) b.samples.push_back(sample(P, 1.5 - 10 * P));
  c.id = 2;
  c.start_event = 1;
  c.G0 = 1.25;
  c.eta = 5.0;
  for (double P : {1e-3, 5e-3, 1e-2}) c.samples.push_back(sample(P, 1.25 + 5 * P));
  r.families = {a, b, c};
  EventRecord e0, e1;
  e0.point = true;
  e0.P = 3e-6;
  e0.dG = 0.5 - 100 * 3e-6 - 10 * 3e-6;
  e1.point = false;
  e1.P = 2e-3;
  e1.dU = -1e-9;
  e1.dG = (1.25 + 5e-3) - (1.5 - 2e-2);
  r.events = {e0, e1};
  return r;
}

TEST(SampleOnGrid, TakesTheFirstStateAtEachPressureAndSplitsG) {
  SeedResult r;
  r.started = true;
  r.path = two_event_path();
  const std::vector<double> grid = {1e-7, 1e-6, 1e-5, 1e-3, 1e-2, 2e-2};
  sample_on_grid(r, grid);
  // P_0 within 1e-4 relative: the start; 1e-3 first on family 1 (before the jump), not family 2.
  EXPECT_EQ(r.family, (std::vector<int>{0, 0, 1, 1, 2, -1}));
  EXPECT_EQ(r.klass, (std::vector<int>{1, 1, -1, -1, 0, 0}));
  EXPECT_DOUBLE_EQ(r.G[3], 1.5 - 10 * 1e-3);
  EXPECT_DOUBLE_EQ(r.G_nonaffine[3], -0.5 * r.G[3]);
  EXPECT_DOUBLE_EQ(r.eta[0], 100.0);
  EXPECT_DOUBLE_EQ(r.eta_nonaffine[0], -1.0);
  EXPECT_EQ(r.G_r[0], 0.0);
  EXPECT_EQ(r.G_r[1], 0.0);
  EXPECT_DOUBLE_EQ(r.G_r[2], r.path.events[0].dG);
  EXPECT_DOUBLE_EQ(r.G_r[4], r.path.events[0].dG + r.path.events[1].dG);
  for (std::size_t k = 0; k + 1 < grid.size(); ++k) EXPECT_DOUBLE_EQ(r.G_f[k] + r.G_r[k], r.G[k]);
  // Beyond the path: nothing.
  EXPECT_TRUE(std::isnan(r.G[5]) && std::isnan(r.G_f[5]) && std::isnan(r.G_r[5]));
  // G_f is continuous across the point change: G_f at the start of family 1 = G at the end of 0.
  EXPECT_NEAR(r.path.families[1].samples[0].G - r.path.events[0].dG, r.path.families[0].samples.back().G, 1e-15);
}

TEST(SampleOnGrid, AJumpAtAFoldIsMeasuredFromTheLastSampleBeforeIt) {
  // At a fold lambda_min -> 0 and the linear-response G of the fold state diverges (here -350);
  // the jump of G there is taken from the sample before the fold state.
  SeedResult r;
  r.started = true;
  r.path = two_event_path();
  FamilyRecord& b = r.path.families[1];
  const double G_before = b.samples[b.samples.size() - 2].G;
  b.samples.back().G = -350.0;
  EventRecord& jump = r.path.events[1];
  jump.kind = EventKind::instability;
  jump.family_before = 1;
  jump.dG = r.path.families[2].samples.front().G + 350.0;
  const double expected = r.path.families[2].samples.front().G - G_before;
  EXPECT_DOUBLE_EQ(change_in_G(r.path, 2), expected);
  EXPECT_DOUBLE_EQ(change_in_G(r.path, 1), r.path.events[0].dG);  // not a fold: the event's dG
  EXPECT_TRUE(std::isnan(change_in_G(r.path, 0)));
  const std::vector<double> grid = {1e-7, 1e-3, 5e-3};
  sample_on_grid(r, grid);
  EXPECT_DOUBLE_EQ(r.G_r[2], r.path.events[0].dG + expected);
  EXPECT_DOUBLE_EQ(r.G_f[2] + r.G_r[2], r.G[2]);
  const EnsembleStatistics st = ensemble_statistics({r}, grid);
  EXPECT_DOUBLE_EQ(st.events.dG[1], expected);
}

TEST(EnsembleStatistics, MeansFractionsAndTheJumpWindow) {
  SeedResult s1, s2, none;
  s1.seed = 1;
  s1.started = s1.completed = true;
  s1.path = two_event_path();
  s2 = s1;
  s2.seed = 2;
  s2.path.families[0].G0 = 3.0;  // <G0> = 2 with standard error 1
  s2.path.families[1].eta = 10.0;
  none.seed = 3;
  none.message = "no start packing";
  const std::vector<double> grid = {1e-7, 1e-5, 2e-3, 1e-2};
  sample_on_grid(s1, grid);
  sample_on_grid(s2, grid);
  sample_on_grid(none, grid);
  const EnsembleStatistics st = ensemble_statistics({s1, s2, none}, grid);
  EXPECT_EQ(st.seeds, 3);
  EXPECT_EQ(st.started, 2);
  EXPECT_EQ(st.completed, 2);
  EXPECT_EQ(st.n, (std::vector<int>{2, 2, 2, 2}));
  EXPECT_DOUBLE_EQ(st.G[1], 1.5 - 10 * 1e-5);
  EXPECT_EQ(st.G_err[1], 0.0);
  EXPECT_DOUBLE_EQ(st.G_f[1] + st.G_r[1], st.G[1]);
  EXPECT_DOUBLE_EQ(st.G_median[1], st.G[1]);  // two equal values
  EXPECT_DOUBLE_EQ(st.G0, 2.0);
  EXPECT_DOUBLE_EQ(st.G0_err, 1.0);
  // eta of the family at P: family 0 (> 0) for both; family 1: s1 < 0, s2 > 0; family 2 > 0.
  EXPECT_EQ(st.p_up, (std::vector<double>{1.0, 0.5, 0.5, 1.0}));
  EXPECT_EQ(st.p_upward_curvature, (std::vector<double>{1.0, 0.0, 0.0, 0.0}));
  ASSERT_EQ(st.families.eta.size(), 6u);
  EXPECT_DOUBLE_EQ(st.frac_eta_positive, 5.0 / 6.0);
  // Events: two per seed; only the jump at P = 2e-3 is inside 1e-3 < P < 1e-2.
  ASSERT_EQ(st.events.P.size(), 4u);
  EXPECT_EQ(st.window_events, 2);
  EXPECT_DOUBLE_EQ(st.jump_fraction, 1.0);
  EXPECT_EQ(st.events.kind[0], "contact_open");
}

TEST(EnsembleStatistics, MediansIgnoreAnOutlierTheMeanFollows) {
  std::vector<SeedResult> seeds(5);
  const std::vector<double> grid = {1e-7};
  const double G[] = {1.0, 2.0, -500.0, 3.0, 4.0};
  for (int s = 0; s < 5; ++s) {
    SeedResult& r = seeds[s];
    r.seed = s;
    r.started = true;
    r.G = {G[s]};
    r.G_f = {G[s] - 0.5};
    r.G_r = {0.5};
    r.G_nonaffine = r.eta = r.eta_nonaffine = {kNaN};
    r.family = {-1};
    r.klass = {0};
  }
  EnsembleStatistics st = ensemble_statistics(seeds, grid);
  EXPECT_DOUBLE_EQ(st.G[0], -98.0);
  EXPECT_DOUBLE_EQ(st.G_median[0], 2.0);
  EXPECT_DOUBLE_EQ(st.G_f_median[0], 1.5);
  EXPECT_DOUBLE_EQ(st.G_r_median[0], 0.5);
  seeds.pop_back();  // even count: the mean of the middle two
  st = ensemble_statistics(seeds, grid);
  EXPECT_DOUBLE_EQ(st.G_median[0], 1.5);
}

TEST(EnsembleStatistics, FitRecoversTheScalingFormOfTheMean) {
  // Seeds scattered symmetrically about the scaling form: their mean is the form itself.
  const double G0 = 2e-3, b = 0.8, chi = 0.9, c = 40.0, beta = 0.5;
  const std::vector<double> grid = log_spaced(1e-7, 1e-2, 26);
  std::vector<SeedResult> seeds;
  for (int s = 0; s < 4; ++s) {
    SeedResult r;
    r.seed = s;
    r.started = r.completed = true;
    const double scatter = (s % 2 ? 1 : -1) * (0.05 + 0.02 * (s / 2));
    for (double P : grid) {
      const double G = scaling_form(P, G0, b, chi, c, beta);
      r.G.push_back(G * (1 + scatter * (1 + std::log10(P) / 20)));
      r.G_nonaffine.push_back(kNaN);
      r.G_f.push_back(r.G.back());
      r.G_r.push_back(0.0);
      r.eta.push_back(kNaN);
      r.eta_nonaffine.push_back(kNaN);
      r.family.push_back(-1);
      r.klass.push_back(0);
    }
    seeds.push_back(r);
  }
  const EnsembleStatistics st = ensemble_statistics(seeds, grid);
  ASSERT_TRUE(st.fit.valid) << st.fit.message;
  EXPECT_NEAR(st.fit.G0, G0, 1e-6 * G0);
  EXPECT_NEAR(st.fit.chi, chi, 1e-6);
  EXPECT_NEAR(st.fit.beta, beta, 1e-6);
  EXPECT_NEAR(st.fit.c, c, 1e-4 * c);
  EXPECT_NEAR(st.fit.b, b, 1e-5 * b);
  EXPECT_GT(st.fit.chi_err, 0.0);  // errors from the standard errors of the means
  ASSERT_TRUE(st.fit_c0.valid) << st.fit_c0.message;
  EXPECT_GT(st.fit_c0.chi2, st.fit.chi2);  // the c = 0 form cannot follow the crossover
}

}  // namespace
}  // namespace phigamma
