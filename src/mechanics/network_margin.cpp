// Margins to contact changes from linear response.
#include "mechanics/network_margin.hpp"

#include <cmath>
#include <limits>

#include "model/affine.hpp"

namespace phigamma {

Vec4 local_velocity(const Term& t, const Eigen::VectorXd& v, int field) {
  Vec4 z = field >= 0 ? zeta_velocity(t, field) : Vec4::Zero();
  z[0] += v[t.dof_B[0]] - v[t.dof_A[0]];
  z[1] += v[t.dof_B[1]] - v[t.dof_A[1]];
  if (t.dof_A[2] >= 0) z[2] += v[t.dof_A[2]];
  if (t.dof_B[2] >= 0) z[3] += v[t.dof_B[2]];
  return z;
}

Vec4 projection_gradient(const Term& t) {
  const Eigen::Vector2d w = t.g.rvec + t.g.s * t.u_A;
  const Eigen::Vector2d uAp(-t.u_A.y(), t.u_A.x()), uBp(-t.u_B.y(), t.u_B.x());
  const double alB = (w - t.d).dot(t.u_B);  // a l_B
  return {t.u_A.x(), t.u_A.y(), w.dot(uAp), alB * uBp.dot(t.u_A)};
}

double network_margin(const Packing& p, const std::vector<Term>& candidates, const FloppyParticles& f,
                      const LinearResponse& lr, int field) {
  double margin = std::numeric_limits<double>::infinity();
  const Eigen::VectorXd& v = lr.nonaffine_velocity[field];
  for (const Term& t : candidates) {
    if (f.rattler[t.key.A] || f.rattler[t.key.B]) continue;
    const Vec4 z = local_velocity(t, v, field);
    const double rate = t.g.grad.dot(z);
    const double gap = std::abs(t.g.r - t.sigma);
    if (rate != 0.0) margin = std::min(margin, gap / std::abs(rate));
    const double lA = p.half_length[t.key.A];
    if (t.g.r < t.sigma && lA > 0) {
      const double srate = projection_gradient(t).dot(z);
      if (srate != 0.0) margin = std::min(margin, std::abs(lA - std::abs(t.g.s_star)) / std::abs(srate));
    }
  }
  return margin;
}

}  // namespace phigamma
