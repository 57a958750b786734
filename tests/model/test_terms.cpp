// Tests of src/model/terms.cpp: C1 continuity and the predicted Hessian jumps of the terms (MODEL.md 5, 13).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Eigenvalues>

#include "support/random_states.hpp"

namespace phigamma {
namespace {

using test::fresh_terms;

constexpr double kPi = std::numbers::pi;

Eigen::Vector2d unit(double t) { return {std::cos(t), std::sin(t)}; }
Eigen::Vector2d perp(const Eigen::Vector2d& v) { return {-v.y(), v.x()}; }

/// The 4 x n_dof map d zeta / d q of a term, built from its dof_A / dof_B (MODEL.md section 4).
Eigen::MatrixXd scatter_matrix(const Term& t, int n_dof) {
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(4, n_dof);
  P(0, t.dof_A[0]) -= 1;
  P(0, t.dof_B[0]) += 1;
  P(1, t.dof_A[1]) -= 1;
  P(1, t.dof_B[1]) += 1;
  if (t.dof_A[2] >= 0) P(2, t.dof_A[2]) += 1;
  if (t.dof_B[2] >= 0) P(3, t.dof_B[2]) += 1;
  return P;
}

struct Eval {
  double U;
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  std::vector<Term> terms;
};

Eval eval(const Packing& p) {
  Eval e;
  e.terms = fresh_terms(p, true);
  e.U = energy(e.terms);
  e.g = gradient(e.terms, p.n_dof());
  e.H = hessian_dense(e.terms, p.n_dof());
  return e;
}

Packing moved(const Packing& p, int dof, double h) {
  Packing m = p;
  m.q[dof] += h;
  return m;
}

/// The active terms other than `key` are far from every switching surface (clamp boundary and
/// contact breaking), so that across the step only `key` changes its kind.
void expect_others_generic(const Packing& p, const TermKey& key) {
  const auto pairs = find_pair_images(p, 0.0, PairSearch::all_pairs);
  for (const Term& t : candidate_terms(p, pairs, false)) {
    if (t.key == key) continue;
    EXPECT_GT(std::abs(t.g.r - t.sigma), 1e-3) << "term A=" << t.key.A << " a=" << t.key.a;
    if (t.g.r < t.sigma && p.shape != Shape::disk) {
      EXPECT_GT(std::abs(std::abs(t.g.s_star) - p.half_length[t.key.A]), 1e-3)
          << "term A=" << t.key.A << " a=" << t.key.a;
    }
  }
}

/// Checks shared by the three switching surfaces. `in` is the side where the term is interior /
/// in contact, `out` the other; the predicted jump is H(in) - H(out) in the limit delta -> 0.
struct JumpResult {
  double jump = 0;            ///< max |predicted jump|
  double mismatch[2] = {0, 0};  ///< max |H(in) - H(out) - predicted| at delta = 1e-6, 1e-7
  double dgrad[2] = {0, 0};     ///< max |grad(in) - grad(out)|
  double dU[2] = {0, 0};        ///< |U(in) - U(out) - grad . (q_in - q_out)|
};

JumpResult check_jump(const Packing& p, int dof, int in_sign, const Eigen::MatrixXd& predicted) {
  JumpResult r;
  r.jump = predicted.cwiseAbs().maxCoeff();
  const Eval c = eval(p);
  const double deltas[2] = {1e-6, 1e-7};
  for (int k = 0; k < 2; ++k) {
    const double delta = deltas[k];
    const Eval in = eval(moved(p, dof, in_sign * delta));
    const Eval out = eval(moved(p, dof, -in_sign * delta));
    r.mismatch[k] = (in.H - out.H - predicted).cwiseAbs().maxCoeff();
    r.dgrad[k] = (in.g - out.g).cwiseAbs().maxCoeff();
    r.dU[k] = std::abs(in.U - out.U - c.g[dof] * 2 * in_sign * delta);
  }
  return r;
}

void expect_c1_with_jump(const JumpResult& r, double min_jump) {
  EXPECT_GT(r.jump, min_jump);
  // Energy continuous: the difference across the surface is the gradient times the step, O(delta^2).
  EXPECT_LT(r.dU[0], 1e-10);
  EXPECT_LT(r.dU[1], 1e-12);
  // Gradient continuous: |Delta grad U| proportional to delta.
  EXPECT_LT(r.dgrad[0], 1e-5);
  EXPECT_GT(r.dgrad[1], 0.0);
  EXPECT_NEAR(r.dgrad[0] / r.dgrad[1], 10.0, 1.0);
  // Hessian jump equals the prediction up to O(delta).
  EXPECT_LT(r.mismatch[0], 1e-4 * r.jump);
  EXPECT_GT(r.mismatch[1], 0.0);
  EXPECT_NEAR(r.mismatch[0] / r.mismatch[1], 10.0, 2.0);
}

/// Two circulo-lines (R = 2, small A = 0, large B = 1) in a large box (no images): the focus
/// a = -1 of B is at s* = s_star along A and at distance y0 from the axis of A; B points away from A.
Packing two_rods(double s_star, double y0) {
  Packing p = make_bidisperse(2, 2.0, 100.0);
  const double theta_A = 0.2, theta_B = theta_A + kPi / 2 + 0.4;
  const Eigen::Vector2d cA(50.3, 49.8);
  const Eigen::Vector2d e = cA + s_star * unit(theta_A) + y0 * perp(unit(theta_A));
  const Eigen::Vector2d cB = e + p.half_length[1] * unit(theta_B);  // e = r_B + a l_B u_B, a = -1
  p.set_centre(0, cA);
  p.set_theta(0, theta_A);
  p.set_centre(1, cB);
  p.set_theta(1, theta_B);
  return p;
}

TEST(TermSmoothness, ClampBoundaryIsC1WithTheRankOneHessianJump) {
  const Packing p = two_rods(/*s_star=*/0.5, /*y0=*/0.5);  // |s*| = l_A = 0.5
  const TermKey key{0, 1, -1, {0, 0}};
  const Term t = evaluate_term(p, key, Projection::interior, 0, true);
  ASSERT_NEAR(t.g.s_star, p.half_length[0], 1e-14);
  ASSERT_LT(t.g.r, t.sigma);
  expect_others_generic(p, key);
  // Moving x_B by +delta increases s* (u_A,x = cos 0.2 > 0): +delta is the clamped side.
  const int dof = p.dof_x(1);
  {
    const Term plus = evaluate_term(moved(p, dof, 1e-7), key, Projection::automatic, 0, false);
    const Term minus = evaluate_term(moved(p, dof, -1e-7), key, Projection::automatic, 0, false);
    ASSERT_FALSE(plus.g.interior);
    ASSERT_EQ(plus.g.end, 1);
    ASSERT_TRUE(minus.g.interior);
  }
  // Prediction (MODEL.md 5): H_interior - H_clamped = (-V') r P^T g g^T P,
  // g = -(1/r) (u_A,x, u_A,y, 0, a l_B u_A . u_B^perp) - nu e_thetaA.
  const Eigen::Vector2d uA = unit(p.theta(0)), uB = unit(p.theta(1));
  const double r = t.g.r;
  const double nu = t.g.n.dot(perp(uA)) >= 0 ? 1.0 : -1.0;
  EXPECT_NEAR(std::abs(t.g.n.dot(perp(uA))), 1.0, 1e-12);
  const double a = key.a, lB = p.half_length[1];
  Vec4 g;
  g << uA.x(), uA.y(), 0.0, a * lB * uA.dot(perp(uB));
  g *= -1.0 / r;
  g[2] -= nu;
  const Eigen::MatrixXd P = scatter_matrix(t, p.n_dof());
  const Eigen::MatrixXd predicted = (-t.dV) * r * P.transpose() * g * g.transpose() * P;
  // Rank 1 and positive semi-definite.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(predicted);
  EXPECT_GT(es.eigenvalues().minCoeff(), -1e-12);
  EXPECT_LT(es.eigenvalues().head(p.n_dof() - 1).cwiseAbs().maxCoeff(), 1e-12);

  const JumpResult res = check_jump(p, dof, /*in_sign=*/-1, predicted);
  expect_c1_with_jump(res, 0.05);
}

TEST(TermSmoothness, ContactBreakingOfRodsIsC1WithTheStiffnessJump) {
  const Packing p = two_rods(/*s_star=*/0.1, /*y0=*/1.2);  // r = sigma_AB = 1.2, interior
  const TermKey key{0, 1, -1, {0, 0}};
  const Term t = evaluate_term(p, key, Projection::automatic, 0, true);
  ASSERT_TRUE(t.g.interior);
  ASSERT_NEAR(t.g.r, t.sigma, 1e-14);
  // Only this term is near contact, and no other term is active on either side.
  for (double h : {-1e-6, 1e-6}) {
    for (const Term& o : candidate_terms(moved(p, p.dof_y(1), h),
                                         find_pair_images(p, 0.0, PairSearch::all_pairs), false)) {
      if (!(o.key == key)) {
        EXPECT_GT(o.g.r - o.sigma, 1e-3);
      }
    }
  }
  // y_B moves the focus along u_A^perp (cos 0.2 > 0): -delta is the side in contact.
  const int dof = p.dof_y(1);
  ASSERT_EQ(fresh_terms(moved(p, dof, -1e-7), false).size(), 1u);
  ASSERT_EQ(fresh_terms(moved(p, dof, 1e-7), false).size(), 0u);
  const Eigen::MatrixXd P = scatter_matrix(t, p.n_dof());
  const Eigen::VectorXd gr = P.transpose() * t.g.grad;
  const Eigen::MatrixXd predicted = p.epsilon / (t.sigma * t.sigma) * gr * gr.transpose();
  const JumpResult res = check_jump(p, dof, /*in_sign=*/-1, predicted);
  expect_c1_with_jump(res, 0.05);
}

TEST(TermSmoothness, ContactBreakingOfDisksIsC1WithTheStiffnessJump) {
  Packing p = make_bidisperse(2, 1.0, 100.0);
  const double sigma = 0.5 * (p.sigma[0] + p.sigma[1]);
  const double phi = 0.7;
  p.set_centre(0, {40.1, 60.2});
  p.set_centre(1, p.centre(0) + sigma * unit(phi));
  const TermKey key{0, 1, 0, {0, 0}};
  const Term t = evaluate_term(p, key, Projection::automatic, 0, true);
  ASSERT_NEAR(t.g.r, sigma, 1e-13);
  const int dof = p.dof_x(1);  // +delta separates (cos 0.7 > 0)
  ASSERT_EQ(fresh_terms(moved(p, dof, -1e-7), false).size(), 1u);
  ASSERT_EQ(fresh_terms(moved(p, dof, 1e-7), false).size(), 0u);
  const Eigen::MatrixXd P = scatter_matrix(t, p.n_dof());
  const Eigen::VectorXd gr = P.transpose() * t.g.grad;
  const Eigen::MatrixXd predicted = p.epsilon / (sigma * sigma) * gr * gr.transpose();
  // For disks the prediction is eps/sigma^2 n n^T in the (x, y) blocks.
  EXPECT_NEAR(predicted(0, 0), std::cos(phi) * std::cos(phi) / (sigma * sigma), 1e-12);
  const JumpResult res = check_jump(p, dof, /*in_sign=*/-1, predicted);
  expect_c1_with_jump(res, 0.05);
}

TEST(TermSmoothness, ParallelAlignedEqualRodsAreC1) {
  // Two equal small rods, parallel and side by side at distance y0 = 0.8, aligned: all four s* are
  // +/- l exactly and, with the strict test, all four terms are clamped. The large particles are far.
  Packing p = make_bidisperse(4, 2.0, 100.0);
  p.set_centre(0, {0.0, 0.0});
  p.set_centre(1, {0.0, 0.8});
  p.set_centre(2, {30.0, 30.0});
  p.set_centre(3, {-30.0, 30.0});
  const auto terms = fresh_terms(p);
  ASSERT_EQ(terms.size(), 4u);
  for (const Term& t : terms) {
    EXPECT_EQ(std::abs(t.g.s_star), p.half_length[0]);
    EXPECT_FALSE(t.g.interior);
    EXPECT_NEAR(t.g.r, 0.8, 1e-15);
  }
  const int dof = p.dof_x(1);  // slide along the common axis
  const Eval c = eval(p);
  double dgrad[2], dUs[2];
  Eigen::MatrixXd Hp, Hm;
  const double deltas[2] = {1e-6, 1e-7};
  for (int k = 0; k < 2; ++k) {
    const Eval plus = eval(moved(p, dof, deltas[k]));
    const Eval minus = eval(moved(p, dof, -deltas[k]));
    // Off the degenerate point two terms are interior and two clamped.
    int n_interior = 0;
    for (const Term& t : plus.terms) n_interior += t.g.interior;
    EXPECT_EQ(n_interior, 2);
    dgrad[k] = std::max((plus.g - c.g).cwiseAbs().maxCoeff(), (minus.g - c.g).cwiseAbs().maxCoeff());
    dUs[k] = std::max(std::abs(plus.U - c.U), std::abs(minus.U - c.U));
    if (k == 0) {
      Hp = plus.H;
      Hm = minus.H;
    }
  }
  // U(x) = 2 V(y0) + 2 V(sqrt(y0^2 + x^2)): even in x, so U changes at O(delta^2).
  EXPECT_LT(dUs[0], 1e-11);
  EXPECT_LT(dUs[1], 1e-13);
  EXPECT_LT(dgrad[0], 1e-5);
  EXPECT_GT(dgrad[1], 0.0);
  EXPECT_NEAR(dgrad[0] / dgrad[1], 10.0, 1.0);
  // The one-sided Hessian limits coincide; H at the degenerate point differs from them (MODEL.md
  // section 5: "0.5"): two extra clamped terms add V'(y0)/y0 each along the axis, with
  // V'(y0) = -(1 - y0/sigma)/sigma = -0.2, so H_xx(0) - H_xx(0+) = 2 (-0.2)/0.8 = -0.5.
  EXPECT_LT((Hp - Hm).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_NEAR(c.H(dof, dof) - Hp(dof, dof), -0.5, 1e-5);
}

TEST(TermSmoothness, CrossedCoresAreAStationaryPointWithTheDocumentedEnergy) {
  // MODEL.md section 5: small + large rod, R = 2, crossing perpendicularly at a common centre.
  Packing p = make_bidisperse(2, 2.0, 100.0);
  p.set_centre(0, {50.0, 50.0});
  p.set_centre(1, {50.0, 50.0});
  p.set_theta(0, 0.0);
  p.set_theta(1, kPi / 2);
  const Eval e = eval(p);
  ASSERT_EQ(e.terms.size(), 4u);
  for (const Term& t : e.terms) EXPECT_TRUE(t.g.interior);
  // (1 - 0.7/1.2)^2 + (1 - 0.5/1.2)^2 = 0.51389
  EXPECT_NEAR(e.U, 0.514, 5e-4);
  EXPECT_LT(e.g.cwiseAbs().maxCoeff(), 1e-12);
  // A local minimum: Hessian eigenvalues 0, 0, 0, 1.94, 2.78, 2.78.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(e.H);
  const Eigen::VectorXd ev = es.eigenvalues();
  const double expected[6] = {0, 0, 0, 1.94, 2.78, 2.78};
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(ev[k], expected[k], 0.01) << "eigenvalue " << k;
}

}  // namespace
}  // namespace phigamma
