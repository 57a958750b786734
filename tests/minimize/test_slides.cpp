// Tests of src/minimize/slides.cpp: line searches that take FIRE along very flat valleys.
#include <gtest/gtest.h>

#include <cmath>

#include "minimize/slides.hpp"

namespace phigamma {
namespace {

// U = x^2 / 2 + eps (y - 1/2)^2 / 2: a stiff direction x and a flat valley along y (its bottom
// within the slides' reach of 1).
constexpr double kEps = 1e-12;
double valley(const Eigen::VectorXd& q, Eigen::VectorXd& g) {
  g.resize(2);
  g << q[0], kEps * (q[1] - 0.5);
  return 0.5 * q[0] * q[0] + 0.5 * kEps * (q[1] - 0.5) * (q[1] - 0.5);
}
Eigen::MatrixXd valley_hessian(const Eigen::VectorXd&) {
  Eigen::MatrixXd H(2, 2);
  H << 1, 0, 0, kEps;
  return H;
}

TEST(SoftModeSlide, ReachesTheBottomOfAFlatQuadraticValleyInOneSearch) {
  Eigen::VectorXd q(2);
  q << 1e-3, 0.0;  // a stiff residual far larger than the valley's force
  ASSERT_TRUE(slide_along_soft_modes(q, valley, valley_hessian(q)));
  EXPECT_EQ(q[0], 1e-3);          // the stiff direction is not touched
  EXPECT_NEAR(q[1], 0.5, 1e-9);  // the parabolic refinement is exact on a quadratic
}

TEST(SoftModeSlide, FarBeyondTheSlideAlongTheFullForce) {
  // Along -grad U the stiff residual makes the energy rise after a step ~1e-3: the valley
  // coordinate moves by ~1e-12 only. This is why the soft-mode slide exists.
  Eigen::VectorXd q(2);
  q << 1e-3, 0.0;
  ASSERT_TRUE(slide_along_force(q, valley));
  EXPECT_LT(std::abs(q[1]), 1e-9);
}

TEST(SoftModeSlide, DoesNothingWithoutASoftModeCarryingForce) {
  auto bowl = [](const Eigen::VectorXd& q, Eigen::VectorXd& g) {
    g = q;
    return 0.5 * q.squaredNorm();
  };
  Eigen::VectorXd q(2);
  q << 1e-3, -2e-3;
  const Eigen::VectorXd q0 = q;
  EXPECT_FALSE(slide_along_soft_modes(q, bowl, Eigen::MatrixXd::Identity(2, 2)));
  EXPECT_EQ(q, q0);
  // A soft mode at the bottom of its valley carries no force either.
  q << 1e-3, 0.5;
  EXPECT_FALSE(slide_along_soft_modes(q, valley, valley_hessian(q)));
}

TEST(FireWithSlides, ConvergesAlongAFlatValleyWhereFireAloneCrawls) {
  FireOptions fo;
  fo.force_tol = 1e-14;
  fo.max_iterations = 200000;
  Eigen::VectorXd q(2), inv_m = Eigen::VectorXd::Ones(2);
  q << 1e-3, 0.0;
  const FireResult alone = fire_minimize(valley, q, inv_m, fo);
  EXPECT_FALSE(alone.converged);  // |y - 1/2| < 1e-2 needs ~2e6 steps of FIRE
  q << 1e-3, 0.0;
  const FireResult slid = fire_with_slides(valley, q, inv_m, fo, valley_hessian);
  EXPECT_TRUE(slid.converged);
  EXPECT_LT(slid.iterations, 60000);
  EXPECT_LT(std::abs(q[1] - 0.5), 1e-2);
}

}  // namespace
}  // namespace phigamma
