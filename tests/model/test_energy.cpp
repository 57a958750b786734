// Tests of src/model/energy.cpp: gradient and Hessian against central differences, invariances,
// force balance of the pair sums, and the predicted energy decrease along the force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "support/jammed_packings.hpp"
#include "support/random_states.hpp"

namespace phigamma {
namespace {

using test::fresh_energy;
using test::fresh_terms;
using test::random_state;
using test::rel_err;

struct Case {
  int N;
  double R;
  double gamma;
};

std::vector<Case> all_cases() {
  std::vector<Case> out;
  for (int N : {6, 16, 64})
    for (double R : {1.0, 1.05, 1.5, 2.0})
      for (double g : {0.0, 0.3, 0.9}) out.push_back({N, R, g});
  return out;
}

class EnergyCase : public ::testing::TestWithParam<Case> {};

TEST_P(EnergyCase, GradientMatchesCentralDifferences) {
  const Case c = GetParam();
  const Packing p0 = random_state(c.N, c.R, 0.9, c.gamma, 11u + c.N);
  ASSERT_GT(fresh_terms(p0).size(), 0u);
  auto U = [&](const Eigen::VectorXd& q) {
    Packing p = p0;
    p.q = q;
    return fresh_energy(p);
  };
  const Eigen::VectorXd g = gradient(fresh_terms(p0, false), p0.n_dof());
  const Eigen::VectorXd g_fd = test::fd_gradient(U, p0.q, 1e-6);
  EXPECT_LT(rel_err(g_fd, g), 1e-6);
}

TEST_P(EnergyCase, HessianMatchesCentralDifferencesOfGradient) {
  const Case c = GetParam();
  const Packing p0 = random_state(c.N, c.R, 0.9, c.gamma, 23u + c.N);
  const int n = p0.n_dof();
  const Eigen::MatrixXd H = hessian_dense(fresh_terms(p0), n);
  Eigen::MatrixXd H_fd(n, n);
  const double h = 1e-6;
  for (int k = 0; k < n; ++k) {
    Packing pp = p0, pm = p0;
    pp.q[k] += h;
    pm.q[k] -= h;
    H_fd.col(k) = (gradient(fresh_terms(pp, false), n) - gradient(fresh_terms(pm, false), n)) / (2 * h);
  }
  EXPECT_LT(rel_err(H_fd, H), 1e-6);
  EXPECT_EQ((H - H.transpose()).cwiseAbs().maxCoeff(), 0.0);
  // Translations are exact zero modes.
  Eigen::VectorXd tx = Eigen::VectorXd::Zero(n), ty = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < p0.N(); ++i) {
    tx[p0.dof_x(i)] = 1;
    ty[p0.dof_y(i)] = 1;
  }
  EXPECT_LT((H * tx).cwiseAbs().maxCoeff(), 1e-12 * H.cwiseAbs().maxCoeff());
  EXPECT_LT((H * ty).cwiseAbs().maxCoeff(), 1e-12 * H.cwiseAbs().maxCoeff());
}

TEST_P(EnergyCase, StiffnessPlusStressIsFullHessian) {
  const Case c = GetParam();
  const Packing p = random_state(c.N, c.R, 0.9, c.gamma, 5u);
  const auto terms = fresh_terms(p);
  const Eigen::MatrixXd H = hessian_dense(terms, p.n_dof());
  const Eigen::MatrixXd Hs = hessian_dense(terms, p.n_dof(), HessianPart::stiffness);
  const Eigen::MatrixXd Hp = hessian_dense(terms, p.n_dof(), HessianPart::stress);
  EXPECT_LT(rel_err(Hs + Hp, H), 1e-14);
  EXPECT_LT(rel_err(hessian_sparse(terms, p.n_dof()).toDense(), H), 1e-15);
}

TEST_P(EnergyCase, ForcesSumToZero) {
  const Case c = GetParam();
  const Packing p = random_state(c.N, c.R, 0.9, c.gamma, 7u);
  const Eigen::VectorXd g = gradient(fresh_terms(p, false), p.n_dof());
  double fx = 0, fy = 0;
  for (int i = 0; i < p.N(); ++i) {
    fx += g[p.dof_x(i)];
    fy += g[p.dof_y(i)];
  }
  EXPECT_LT(std::abs(fx) + std::abs(fy), 1e-12 * g.cwiseAbs().maxCoeff());
}

TEST_P(EnergyCase, InvariantUnderTranslationRelabellingAndLatticeShift) {
  const Case c = GetParam();
  const Packing p = random_state(c.N, c.R, 0.9, c.gamma, 9u);
  const double U0 = fresh_energy(p);
  ASSERT_GT(U0, 0.0);
  // Global translation.
  Packing t = p;
  for (int i = 0; i < p.N(); ++i) t.set_centre(i, p.centre(i) + Eigen::Vector2d(0.37, -1.91));
  EXPECT_NEAR(fresh_energy(t), U0, 1e-13 * U0);
  // Lattice shift of single particles, and theta -> theta + pi.
  Packing s = p;
  for (int i = 0; i < p.N(); i += 2) s.set_centre(i, p.centre(i) + p.box.shift(2 - i % 3, -1 + i % 2));
  for (int i = 1; i < p.N(); i += 3) s.set_theta(i, p.theta(i) + std::numbers::pi);
  EXPECT_NEAR(fresh_energy(s), U0, 1e-13 * U0);
  // gamma -> gamma + 1 describes the same lattice.
  Packing g1 = p;
  g1.box.gamma += 1.0;
  EXPECT_NEAR(fresh_energy(g1), U0, 1e-13 * U0);
  Packing gm = p;
  gm.box.gamma -= 3.0;
  EXPECT_NEAR(fresh_energy(gm), U0, 1e-13 * U0);
  // Relabelling within each species (sizes must stay attached to their particles).
  Packing r = p;
  const int half = p.N() / 2;
  for (int i = 0; i < half; ++i) {
    const int src = (i + 1) % half;
    r.set_centre(i, p.centre(src));
    r.set_theta(i, p.theta(src));
    const int srcl = half + (i + 2) % half;
    r.set_centre(half + i, p.centre(srcl));
    r.set_theta(half + i, p.theta(srcl));
  }
  EXPECT_NEAR(fresh_energy(r), U0, 1e-13 * U0);
}

TEST_P(EnergyCase, StepAlongForceLowersEnergyAsPredicted) {
  const Case c = GetParam();
  const Packing p = random_state(c.N, c.R, 0.9, c.gamma, 13u);
  const auto terms = fresh_terms(p);
  const Eigen::VectorXd g = gradient(terms, p.n_dof());
  const Eigen::MatrixXd H = hessian_dense(terms, p.n_dof());
  const double h = 1e-5 / g.norm();
  Packing s = p;
  s.q -= h * g;
  const double predicted = -h * g.squaredNorm() + 0.5 * h * h * g.dot(H * g);
  const double actual = fresh_energy(s) - fresh_energy(p);
  EXPECT_LT(actual, 0.0);
  EXPECT_NEAR(actual, predicted, 1e-3 * std::abs(predicted));
}

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  const Case& c = info.param;
  return "N" + std::to_string(c.N) + "_R" + std::to_string(static_cast<int>(c.R * 100)) + "_g" +
         std::to_string(static_cast<int>(c.gamma * 10));
}

// U is invariant under translation, so its spread over translated copies is round-off. With a
// small overlap delta that round-off is ~eps L |V'| ~ eps L delta, far above eps U ~ eps delta^2:
// energy_roundoff must cover it (the trust region judges its steps by it).
TEST(EnergyRoundoff, BoundsTheSpreadOfTheEnergyOverTranslations) {
  for (double R : {1.0, 2.0}) {
    Packing p = make_bidisperse(2, R, 5.0, 0.3);
    const double sigma = 1.2, delta = 1e-6;  // sigma_AB of a small and a large particle
    p.set_centre(0, Eigen::Vector2d(1.1, 2.3));
    p.set_centre(1, Eigen::Vector2d(1.1, 2.3) + sigma * (1 - delta) * Eigen::Vector2d(0.6, 0.8));
    if (R > 1) {
      // Parallel rods side by side: the centre line is perpendicular to both.
      p.set_theta(0, std::atan2(-0.6, 0.8));
      p.set_theta(1, std::atan2(-0.6, 0.8));
    }
    const auto terms = fresh_terms(p, false);
    // One term for disks; parallel rods touch along their length, one term per end.
    ASSERT_EQ(terms.size(), R > 1 ? 2u : 1u) << "R " << R;
    const double U0 = energy(terms);
    ASSERT_NEAR(U0, terms.size() * 0.5 * delta * delta, 1e-3 * U0) << "R " << R;
    double spread = 0;
    for (int k = 1; k <= 400; ++k) {
      Packing t = p;
      const Eigen::Vector2d shift(0.0137 * k, -0.0071 * k);
      for (int i = 0; i < 2; ++i) t.set_centre(i, p.centre(i) + shift);
      spread = std::max(spread, std::abs(fresh_energy(t) - U0));
    }
    const double bound = energy_roundoff(terms, p.box.L);
    std::printf("[ measured ] R %.0f: U %.2e, spread %.2e, energy_roundoff %.2e, eps U %.2e\n", R, U0, spread, bound,
                std::numeric_limits<double>::epsilon() * U0);
    EXPECT_GT(spread, 1e3 * std::numeric_limits<double>::epsilon() * U0) << "R " << R;
    EXPECT_LT(spread, 16 * bound) << "R " << R;
  }
}

// The gradient is invariant under translation too, so its spread over translated copies of a
// jammed packing is its round-off, which gradient_roundoff must cover without overstating it by
// orders of magnitude (the trust region takes a gradient within it of the model's as the model's).
TEST(GradientRoundoff, BoundsTheSpreadOfTheGradientOverTranslations) {
  for (double R : {1.0, 1.5}) {
    const CompressionResult& j = test::jammed(16, R, 1e-4, 1);
    ASSERT_TRUE(j.converged) << j.message;
    const Packing& p = j.packing;
    const auto terms = fresh_terms(p);
    const Eigen::VectorXd g0 = gradient(terms, p.n_dof());
    double spread = 0;
    for (int k = 1; k <= 200; ++k) {
      Packing t = p;
      const Eigen::Vector2d shift(0.0137 * k, -0.0071 * k);
      for (int i = 0; i < p.N(); ++i) t.set_centre(i, p.centre(i) + shift);
      spread = std::max(spread, (gradient(fresh_terms(t, false), p.n_dof()) - g0).norm());
    }
    const double bound = gradient_roundoff(terms, p.box.L);
    std::printf("[ measured ] R %.1f: %zu terms, |g| %.2e, spread %.2e, gradient_roundoff %.2e\n", R, terms.size(),
                g0.norm(), spread, bound);
    EXPECT_GT(spread, 0.0) << "R " << R;
    EXPECT_LT(spread, 2 * bound) << "R " << R;
    EXPECT_GT(spread, 0.05 * bound) << "R " << R;
  }
}

INSTANTIATE_TEST_SUITE_P(AllShapes, EnergyCase, ::testing::ValuesIn(all_cases()), case_name);

}  // namespace
}  // namespace phigamma
