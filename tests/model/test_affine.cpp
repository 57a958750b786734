// Tests of src/model/affine.cpp: the finite affine maps, per-term path derivatives, the affine
// second derivatives (G_affine and friends) and Xi, each against finite differences (MODEL.md 6, 8).
#include <gtest/gtest.h>

#include "model/stress.hpp"
#include "support/random_states.hpp"

namespace phigamma {
namespace {

using test::fresh_terms;
using test::random_state;
using test::rel_err;

/// dU/dmu along the affine field mu (A Sigma for shear, -2 A P for scaling) at the state p.
Eigen::Vector2d affine_first(const Packing& p) {
  return affine_derivatives(fresh_terms(p), p.n_dof()).dU;
}

void move_along(Packing& p, int field, double h) {
  if (field == field_shear) {
    apply_shear(p, h);
  } else {
    apply_scaling(p, std::exp(h));
  }
}

struct Case {
  int N;
  double R;
  double gamma;
};
class AffineCase : public ::testing::TestWithParam<Case> {};

TEST_P(AffineCase, FirstDerivativesAreSigmaAndPressure) {
  const Case c = GetParam();
  const Packing p = random_state(c.N, c.R, 0.85, c.gamma, 51u);
  const auto terms = fresh_terms(p);
  const AffineDerivatives a = affine_derivatives(terms, p.n_dof());
  const double A = p.box.area();
  EXPECT_NEAR(a.dU[0] / A, shear_stress(terms, p.box), 1e-14 * std::abs(a.dU[1] / A));
  EXPECT_NEAR(-a.dU[1] / (2 * A), pressure(terms, p.box), 1e-14 * std::abs(a.dU[1] / A));
}

TEST_P(AffineCase, SecondDerivativesMatchDifferencesAlongTheAffinePaths) {
  const Case c = GetParam();
  const Packing p = random_state(c.N, c.R, 0.85, c.gamma, 53u);
  const AffineDerivatives a = affine_derivatives(fresh_terms(p), p.n_dof());
  const double h = 1e-5;
  for (int nu = 0; nu < 2; ++nu) {
    Packing pp = p, pm = p;
    move_along(pp, nu, h);
    move_along(pm, nu, -h);
    const Eigen::Vector2d fd = (affine_first(pp) - affine_first(pm)) / (2 * h);
    for (int mu = 0; mu < 2; ++mu) {
      EXPECT_NEAR(fd[mu], a.d2U(mu, nu), 1e-7 * a.d2U.cwiseAbs().maxCoeff()) << mu << nu;
    }
  }
  EXPECT_NEAR(a.d2U(0, 1), a.d2U(1, 0), 1e-15 * a.d2U.cwiseAbs().maxCoeff());
}

TEST_P(AffineCase, XiIsTheGradientOfTheAffineDerivative) {
  const Case c = GetParam();
  const Packing p = random_state(c.N, c.R, 0.85, c.gamma, 57u);
  const AffineDerivatives a = affine_derivatives(fresh_terms(p), p.n_dof());
  for (int mu = 0; mu < 2; ++mu) {
    auto f = [&](const Eigen::VectorXd& q) {
      Packing s = p;
      s.q = q;
      return affine_first(s)[mu];
    };
    EXPECT_LT(rel_err(test::fd_gradient(f, p.q, 1e-6), a.Xi[mu]), 1e-7) << mu;
  }
}

TEST_P(AffineCase, XiMinusKIsTheDerivativeOfTheGradientAlongThePath) {
  // Xi_alt = d(grad U)/dgamma along the affine path = Xi - K (MODEL.md section 8).
  const Case c = GetParam();
  const Packing p = random_state(c.N, c.R, 0.85, c.gamma, 59u);
  const int n = p.n_dof();
  const Eigen::VectorXd g = gradient(fresh_terms(p, false), n);
  const AffineDerivatives a = affine_derivatives(fresh_terms(p), n);
  Eigen::VectorXd K = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < p.N(); ++i) {
    K[p.dof_y(i)] = g[p.dof_x(i)];
    if (p.dof_theta(i) >= 0) K[p.dof_theta(i)] = -std::sin(2 * p.theta(i)) * g[p.dof_theta(i)];
  }
  const double h = 1e-6;
  Packing pp = p, pm = p;
  apply_shear(pp, h);
  apply_shear(pm, -h);
  const Eigen::VectorXd fd =
      (gradient(fresh_terms(pp, false), n) - gradient(fresh_terms(pm, false), n)) / (2 * h);
  EXPECT_LT(rel_err(fd, a.Xi[0] - K), 1e-7);
}

TEST_P(AffineCase, PerTermPathDerivatives) {
  const Case c = GetParam();
  const Packing p = random_state(c.N, c.R, 0.85, c.gamma, 61u);
  const auto terms = fresh_terms(p);
  for (int mu = 0; mu < 2; ++mu) {
    for (double h : {1e-5, 1e-4}) {  // 1e-5 for the first derivative, 1e-4 for the second
      Packing pp = p, pm = p;
      move_along(pp, mu, h);
      move_along(pm, mu, -h);
      for (const Term& t : terms) {
        const Projection m = t.g.interior ? Projection::interior : Projection::clamped;
        const Term tp = evaluate_term(pp, t.key, m, t.g.end, false);
        const Term tm = evaluate_term(pm, t.key, m, t.g.end, false);
        const TermPathDerivatives r = term_path_derivatives(t);
        if (h < 5e-5) {
          EXPECT_NEAR((tp.g.r - tm.g.r) / (2 * h), r.r1[mu], 1e-8);
        } else {
          EXPECT_NEAR((tp.g.r + tm.g.r - 2 * t.g.r) / (h * h), r.r2(mu, mu), 1e-5);
        }
      }
    }
  }
}

TEST(AffineMaps, ShearRotatesAxesLikeTheDirectionVector) {
  Packing p = random_state(6, 2.0, 0.5, 0.1, 3u);
  Packing s = p;
  apply_shear(s, 0.37);
  EXPECT_DOUBLE_EQ(s.box.gamma, p.box.gamma + 0.37);
  for (int i = 0; i < p.N(); ++i) {
    const double th = p.theta(i);
    const Eigen::Vector2d u(std::cos(th) + 0.37 * std::sin(th), std::sin(th));
    const Eigen::Vector2d v(std::cos(s.theta(i)), std::sin(s.theta(i)));
    EXPECT_NEAR(u.normalized().dot(v), 1.0, 1e-14);
    EXPECT_LT(std::abs(s.theta(i) - th), std::numbers::pi / 2);  // branch-continuous
    EXPECT_DOUBLE_EQ(s.q[s.dof_x(i)], p.q[p.dof_x(i)] + 0.37 * p.q[p.dof_y(i)]);
  }
  // Maps compose additively.
  Packing t = p;
  apply_shear(t, 0.2);
  apply_shear(t, 0.17);
  EXPECT_LT((t.q - s.q).cwiseAbs().maxCoeff(), 1e-13);
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (int N : {6, 16})
    for (double R : {1.0, 1.05, 1.5, 2.0})
      for (double g : {0.0, 0.3, 0.9}) out.push_back({N, R, g});
  return out;
}
INSTANTIATE_TEST_SUITE_P(AllShapes, AffineCase, ::testing::ValuesIn(cases()));

}  // namespace
}  // namespace phigamma
