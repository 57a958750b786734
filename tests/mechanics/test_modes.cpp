// Tests of src/mechanics/modes.cpp and the stability side of linear_response.cpp (issue 3,
// acceptance 3 and 4): G_nonaffine >= 0 and a positive non-rattler Hessian on every packing tested,
// isostatic counting N_c = N_c^0 - N_q at P = 1e-7 for 20 seeds of N = 16 disks (the N = 16
// circulo-line ensembles take 100-150 s each and are in test_modes_slow.cpp with N = 64), and the
// mode decomposition and classification of analyse_modes.
#include <gtest/gtest.h>

#include <algorithm>

#include "mechanics/modes_checks.hpp"

namespace phigamma {
namespace {

TEST(Counting, N16DisksAreIsostaticForNinetyPercentOfSeeds) { test::check_counting_ensemble(16, 1.0, 20); }

TEST(Stability, NonAffinePartIsNonNegativeAndHessianPositiveAtHigherPressures) {
  // Acceptance 3 on the packings of the linear-response tests (P = 1e-6, 1e-3).
  for (int N : {6, 16}) {
    for (double R : {1.0, 1.5, 2.0}) {
      for (double P : {1e-6, 1e-3}) {
        test::StabilityTally t;
        for (int s = 1; s <= 2; ++s) {
          const CompressionResult& c = test::jammed(N, R, P, s);
          if (!c.converged) continue;  // compression is tested in tests/protocols
          SCOPED_TRACE(test::case_label(N, R, P) + " seed " + std::to_string(s));
          test::check_stability(c.packing, t);
        }
        std::printf("[ measured ] stability %s: %d packings, G < 0 in %d, min G_na/G_a %.3e, min "
                    "eigenvalue %.3e\n",
                    test::case_label(N, R, P).c_str(), t.packings, t.negative_G, t.worst_nonaffine,
                    t.smallest_eigenvalue);
        EXPECT_GE(t.packings, 1);
      }
    }
  }
}

/// analyse_modes on one packing: ordering, kinds, quartic modes.
void check_modes(const Packing& p, const std::string& label) {
  SCOPED_TRACE(label);
  const auto terms = test::active_terms_of(p);
  const ModeAnalysis m = analyse_modes(p, terms);
  const int n = p.n_dof();
  ASSERT_EQ(m.eigenvalues.size(), n);
  ASSERT_EQ(m.eigenvectors.cols(), n);
  ASSERT_EQ(static_cast<int>(m.kind.size()), n);
  for (int k = 1; k < n; ++k) EXPECT_LE(m.eigenvalues[k - 1], m.eigenvalues[k]);
  // Orthonormal eigenvectors of the mass-weighted Hessian.
  EXPECT_LT((m.eigenvectors.transpose() * m.eigenvectors - Eigen::MatrixXd::Identity(n, n))
                .cwiseAbs()
                .maxCoeff(),
            1e-10);
  std::map<ModeKind, int> count;
  for (ModeKind k : m.kind) ++count[k];
  EXPECT_EQ(count[ModeKind::translation], 2);
  EXPECT_EQ(count[ModeKind::quartic], m.count.quartic_modes);
  EXPECT_EQ(count[ModeKind::slider], m.floppy.n_sliders);
  // No mode is unstable beyond round-off.
  const double lmax = m.eigenvalues.cwiseAbs().maxCoeff();
  EXPECT_GT(m.eigenvalues[0], -1e-10 * lmax);
  // Quartic modes: their curvature comes from the stress matrix (stiffness share ~0), and they are
  // the softest non-zero modes; normal modes are carried by the stiffness matrix.
  double max_quartic_sf = 0, max_quartic_lambda = 0, min_normal_sf = 1e300;
  std::vector<double> normal_sf;
  for (int k = 0; k < n; ++k) {
    if (m.kind[k] == ModeKind::quartic) {
      max_quartic_sf = std::max(max_quartic_sf, m.stiffness_fraction[k]);
      max_quartic_lambda = std::max(max_quartic_lambda, m.eigenvalues[k]);
      EXPECT_GT(m.eigenvalues[k], 0.0);
    } else if (m.kind[k] == ModeKind::normal) {
      normal_sf.push_back(m.stiffness_fraction[k]);
      min_normal_sf = std::min(min_normal_sf, m.stiffness_fraction[k]);
    }
  }
  std::sort(normal_sf.begin(), normal_sf.end());
  const double median_normal_sf = normal_sf.empty() ? 0 : normal_sf[normal_sf.size() / 2];
  const double P = m.count.quartic_modes > 0 ? pressure_of(p) : 0;
  std::printf("[ measured ] modes %s: N_q %d N_s %d N_r %d extra %d; quartic: max stiffness share "
              "%.2e, max lambda/P %.2f; normal: min share %.2e, median %.3f\n",
              label.c_str(), m.count.quartic_modes, m.floppy.n_sliders, m.floppy.n_rattlers,
              m.floppy.extra_zero_modes, max_quartic_sf, P > 0 ? max_quartic_lambda / P : 0.0,
              min_normal_sf, median_normal_sf);
  if (m.count.quartic_modes > 0) {
    // The stiffness share of a quartic mode grows like P (measured: 2e-4 at P = 1e-6, 2e-2 at 1e-4).
    EXPECT_LT(max_quartic_sf, P < 1e-5 ? 1e-3 : 0.05);
    EXPECT_LT(max_quartic_lambda, 100 * P);  // eigenvalues ~ P
  }
  EXPECT_GT(median_normal_sf, 0.5);
}

TEST(AnalyseModes, OrderingKindsAndQuarticModes) {
  for (double R : {1.0, 1.5, 2.0}) {
    for (double P : {1e-6, 1e-4}) {
      const CompressionResult& c = test::jammed(16, R, P, 1);
      ASSERT_TRUE(c.converged) << c.message;
      check_modes(c.packing, test::case_label(16, R, P));
    }
  }
}

// FAILS with the current src/mechanics/modes.cpp (see the report of the test session). The N = 16
// disk packing at P = 1e-4 (seed 1) has one rattler without any contact: H has a four-dimensional
// null space (two translations, two rattler translations) whose eigenvectors come out of the
// eigensolver in an arbitrary rotation. analyse_modes classifies each eigenvector by its own weights
// (> 0.5 on the translations, > 0.5 on the rattler), so a mixed vector is labelled "zero" (a
// collective floppy mode) although FloppyParticles reports extra_zero_modes = 0. The kinds should
// be assigned to the subspaces (e.g. by rotating the null space onto translations, rattler dofs and
// slider axes first), not to whichever basis vectors the solver returns.
TEST(AnalyseModes, ClassifiesTheZeroModesOfAContactFreeRattler) {
  const CompressionResult& c = test::jammed(16, 1.0, 1e-4, 1);
  ASSERT_TRUE(c.converged) << c.message;
  const Packing& p = c.packing;
  const auto terms = test::active_terms_of(p);
  const ModeAnalysis m = analyse_modes(p, terms);
  ASSERT_EQ(m.floppy.n_rattlers, 1);
  int contact_free = 0;
  for (int i = 0; i < p.N(); ++i) {
    if (!m.floppy.rattler[i]) continue;
    bool touched = false;
    for (const Term& t : terms) touched = touched || t.key.A == i || t.key.B == i;
    contact_free += !touched;
  }
  ASSERT_EQ(contact_free, 1);
  std::map<ModeKind, int> count;
  for (ModeKind k : m.kind) ++count[k];
  std::printf("[ measured ] N16 disks P=1e-4 seed 1: kinds translation %d, rattler %d, zero %d "
              "(extra_zero_modes %d)\n",
              count[ModeKind::translation], count[ModeKind::rattler], count[ModeKind::zero],
              m.floppy.extra_zero_modes);
  EXPECT_EQ(count[ModeKind::translation], 2);
  EXPECT_EQ(count[ModeKind::rattler], 2);
  EXPECT_EQ(count[ModeKind::zero], m.floppy.extra_zero_modes);
}

}  // namespace
}  // namespace phigamma
