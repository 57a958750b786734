// Stress observables from terms.
#include "model/stress.hpp"

#include <cmath>

namespace phigamma {

double r_gamma(const Term& t) {
  const double sA = t.u_A.y(), sB = t.u_B.y();
  return t.g.grad[0] * t.d.y() - t.g.grad[2] * sA * sA - t.g.grad[3] * sB * sB;
}

double pressure(const std::vector<Term>& terms, const Box& box) {
  double s = 0;
  for (const Term& t : terms) s += t.dV * t.g.n.dot(t.d);
  return s == 0 ? 0.0 : -s / (2.0 * box.area());  // no contact: P = +0, not -0
}

double shear_stress(const std::vector<Term>& terms, const Box& box) {
  double s = 0;
  for (const Term& t : terms) s += t.dV * r_gamma(t);
  return s / box.area();
}

Eigen::Matrix2d love_stress(const std::vector<Term>& terms, const Box& box) {
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  for (const Term& t : terms) {
    const Eigen::Vector2d F = -t.dV * t.g.n;
    S += F * t.d.transpose() + t.d * F.transpose();
  }
  return S / (2.0 * box.area());
}

}  // namespace phigamma
