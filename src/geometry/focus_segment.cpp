// Focus-to-segment distance and its analytic derivatives (MODEL.md section 4).
#include "geometry/focus_segment.hpp"

#include <cmath>

namespace phigamma {

FocusSegment focus_segment(const Eigen::Vector2d& d, const Eigen::Vector2d& uA,
                           const Eigen::Vector2d& uB, double l_A, double l_B, int a, Projection mode,
                           int end, bool want_hessian) {
  FocusSegment g;
  focus_segment(d, uA, uB, l_A, l_B, a, mode, end, want_hessian, g);
  return g;
}

void focus_segment(const Eigen::Vector2d& d, const Eigen::Vector2d& uA, const Eigen::Vector2d& uB, double l_A,
                   double l_B, int a, Projection mode, int end, bool want_hessian, FocusSegment& g) {
  g.end = 0;
  const Eigen::Vector2d uAp(-uA.y(), uA.x());
  const Eigen::Vector2d uBp(-uB.y(), uB.x());
  const double alB = a * l_B;
  const Eigen::Vector2d w = d + alB * uB;
  g.s_star = w.dot(uA);
  switch (mode) {
    case Projection::automatic:
      g.interior = std::abs(g.s_star) < l_A;
      if (g.interior) {
        g.s = g.s_star;
      } else {
        g.end = g.s_star >= 0 ? 1 : -1;
        g.s = g.end * l_A;
      }
      break;
    case Projection::interior:
      g.interior = true;
      g.s = g.s_star;
      break;
    case Projection::clamped:
      g.interior = false;
      g.end = end >= 0 ? 1 : -1;
      g.s = g.end * l_A;
      break;
  }
  g.rvec = w - g.s * uA;
  g.r = g.rvec.norm();
  g.n = g.r > 0 ? Eigen::Vector2d(g.rvec / g.r) : Eigen::Vector2d(uAp);
  const double n_uAp = g.n.dot(uAp);
  const double n_uBp = g.n.dot(uBp);
  g.grad << g.n.x(), g.n.y(), -g.s * n_uAp, alB * n_uBp;
  if (!want_hessian) return;

  g.hess.setZero();
  if (g.interior) {
    // r = nu * (w . u_A^perp) with nu = +/-1 fixed: closed form, MODEL.md section 4.
    const double nu = n_uAp >= 0 ? 1.0 : -1.0;
    g.hess(0, 2) = g.hess(2, 0) = -nu * uA.x();
    g.hess(1, 2) = g.hess(2, 1) = -nu * uA.y();
    g.hess(2, 2) = -nu * w.dot(uAp);  // = -r, written so it stays exact for frozen terms
    g.hess(2, 3) = g.hess(3, 2) = -nu * alB * uA.dot(uBp);
    g.hess(3, 3) = -alB * g.n.dot(uB);
  } else {
    const Eigen::Vector2d t(-g.n.y(), g.n.x());
    Vec4 tau;
    tau << t.x(), t.y(), -g.s * g.n.dot(uA), alB * g.n.dot(uB);
    g.hess = tau * tau.transpose() / g.r;
    g.hess(2, 2) += g.s * g.n.dot(uA);
    g.hess(3, 3) += -alB * g.n.dot(uB);
  }
}

FocusSegment focus_segment(const Eigen::Vector2d& d, double theta_A, double theta_B, double l_A,
                           double l_B, int a, Projection mode, int end, bool want_hessian) {
  return focus_segment(d, {std::cos(theta_A), std::sin(theta_A)}, {std::cos(theta_B), std::sin(theta_B)},
                       l_A, l_B, a, mode, end, want_hessian);
}

}  // namespace phigamma
