// Tests of src/minimize/relax.cpp: FIRE + Newton from random overlapping states converges, to
// round-off force balance when the state is jammed and by the energy rule when it is not.
#include <gtest/gtest.h>

#include <cstdio>

#include "minimize/relax.hpp"
#include "model/affine.hpp"
#include "model/crossings.hpp"
#include "support/jammed_packings.hpp"
#include "support/random_states.hpp"

namespace phigamma {
namespace {

struct Case {
  int N;
  double R;
  double phi;
};

std::string name(const ::testing::TestParamInfo<Case>& info) {
  return "N" + std::to_string(info.param.N) + "_R" + std::to_string(int(info.param.R * 100)) + "_phi" +
         std::to_string(int(info.param.phi * 100));
}

/// Relax and check the result against a fresh evaluation; returns the result.
RelaxResult relax_and_check(Packing& p, const std::string& label) {
  const double U0 = test::fresh_energy(p);
  EXPECT_GT(U0, 0.0);
  const RelaxResult r = relax(p);
  const double residual = test::max_residual(p);
  std::printf("[ measured ] relax %s: converged %d, jammed %d, U/N %.3e, residual %.2e, FIRE %ld + "
              "Newton %d iterations, crossed pairs %d%s%s\n",
              label.c_str(), r.converged, r.jammed, r.energy / p.N(), residual, r.fire_iterations,
              r.newton_iterations, crossed_segment_pairs(p), r.message.empty() ? "" : ": ",
              r.message.c_str());
  EXPECT_LT(r.energy, U0);
  EXPECT_NEAR(test::fresh_energy(p), r.energy, 1e-12 * U0);
  EXPECT_NEAR(r.max_force, residual, 1e-20);
  if (r.converged && r.jammed) {
    EXPECT_GT(r.newton_iterations, 0);
    EXPECT_LT(residual, 1e-13);
  } else if (r.converged) {
    EXPECT_LT(r.energy / p.N(), 1e-20);
  } else {
    EXPECT_FALSE(r.message.empty());  // non-convergence is never silent
  }
  return r;
}

// Disks (any N) and circulo-lines at N = 6: always converge from random overlapping states.
class RelaxCase : public ::testing::TestWithParam<Case> {};

TEST_P(RelaxCase, ConvergesFromARandomOverlappingState) {
  const Case c = GetParam();
  for (unsigned seed : {1u, 2u, 3u}) {
    Packing p = test::random_state(c.N, c.R, c.phi, 0.3, seed);
    const RelaxResult r = relax_and_check(p, name({c, 0}) + " seed " + std::to_string(seed));
    ASSERT_TRUE(r.converged) << r.message;
    if (c.R == 1.0 && c.phi >= 0.88) EXPECT_TRUE(r.jammed);  // disks jam near phi = 0.84
    if (c.phi <= 0.5 && c.R == 1.0) EXPECT_FALSE(r.jammed);
  }
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (int N : {6, 16, 64})
    for (double phi : {0.5, 0.8, 0.9}) out.push_back({N, 1.0, phi});
  for (double R : {1.5, 2.0})
    for (double phi : {0.5, 0.8, 0.9}) out.push_back({6, R, phi});
  return out;
}

INSTANTIATE_TEST_SUITE_P(RandomStates, RelaxCase, ::testing::ValuesIn(cases()), name);

TEST(Relax, CirculoLinesConvergeFromAnOverlappingUncrossedState) {
  // A jammed packing compressed affinely by 1% in phi: overlapping (P rises ~100x), cores not crossed.
  for (double R : {1.5, 2.0}) {
    for (int N : {6, 16}) {
      const CompressionResult& c = test::jammed(N, R, 1e-3, 1);
      ASSERT_TRUE(c.converged) << c.message;
      Packing p = c.packing;
      scale_to_phi(p, packing_fraction(p) * 1.01);
      ASSERT_EQ(crossed_segment_pairs(p), 0);
      const RelaxResult r = relax_and_check(p, "compressed N=" + std::to_string(N) + " R=" + std::to_string(R));
      ASSERT_TRUE(r.converged) << r.message;
      EXPECT_TRUE(r.jammed);
      EXPECT_EQ(crossed_segment_pairs(p), 0);
    }
  }
}

TEST(Relax, RandomCirculoLineStatesConvergeOrReportCrossedCores) {
  // Random overlapping circulo-lines at N = 16 mostly relax into crossed-core states, the spurious
  // minima of MODEL.md section 5 (nearly flat, with residuals that stall near 1e-11). relax() may
  // fail there but must say so; every uncrossed end state must be at round-off balance.
  int converged = 0, crossed = 0, failed_uncrossed = 0, n = 0;
  for (double R : {1.5, 2.0}) {
    for (unsigned seed : {1u, 2u, 3u, 4u}) {
      Packing p = test::random_state(16, R, 0.9, 0.3, seed);
      const RelaxResult r = relax_and_check(p, "random N=16 R=" + std::to_string(R) + " seed " +
                                                   std::to_string(seed));
      ++n;
      converged += r.converged;
      const bool x = crossed_segment_pairs(p) > 0;
      crossed += x;
      if (!r.converged && !x) ++failed_uncrossed;
    }
  }
  std::printf("[ measured ] random N=16 circulo-lines at phi 0.9: converged %d/%d, crossed %d/%d\n",
              converged, n, crossed, n);
  EXPECT_EQ(failed_uncrossed, 0);
}

// The trust-region relaxation at the fixed box against FIRE + Newton, from a jammed packing sheared
// by 1e-3: the same minimum (positions up to the translation, which neither fixes).
class TrustRegionAtFixedBox : public ::testing::TestWithParam<double> {};

TEST_P(TrustRegionAtFixedBox, AgreesWithFireAndNewton) {
  const CompressionResult& j = test::jammed(6, GetParam(), 1e-3, 1);
  ASSERT_TRUE(j.converged) << j.message;
  Packing start = j.packing;
  apply_shear(start, 1e-3);
  Packing by_fire = start, by_tr = start;
  const RelaxResult rf = relax(by_fire);
  const RelaxResult rt = relax_trust_region(by_tr);
  ASSERT_TRUE(rf.converged) << rf.message;
  ASSERT_TRUE(rt.converged) << rt.message;
  Eigen::VectorXd dq = by_tr.q - by_fire.q;
  const Eigen::Vector2d shift = by_tr.centre(0) - by_fire.centre(0);
  for (int i = 0; i < by_tr.N(); ++i) {
    dq[by_tr.dof_x(i)] -= shift.x();
    dq[by_tr.dof_y(i)] -= shift.y();
  }
  std::printf("[ measured ] R = %g: trust region %d iterations, max |dq| %.1e, U %.6e vs %.6e\n", GetParam(),
              rt.newton_iterations, dq.cwiseAbs().maxCoeff(), rt.energy, rf.energy);
  EXPECT_LT(test::max_residual(by_tr), 1e-14);
  EXPECT_LT(dq.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(rt.energy, rf.energy, 1e-9 * rf.energy);
  EXPECT_LT(rt.newton_iterations, 100);
}

INSTANTIATE_TEST_SUITE_P(N6, TrustRegionAtFixedBox, ::testing::Values(1.0, 2.0), [](const auto& info) {
  return info.param == 1.0 ? std::string("disks") : std::string("R2");
});

}  // namespace
}  // namespace phigamma
