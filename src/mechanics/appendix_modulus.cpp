// Paper Appendix A, with the corrections of MODEL.md section 12.
#include "mechanics/appendix_modulus.hpp"

#include <cmath>

namespace phigamma {

double appendix_d2U_dgamma2(const Term& t) {
  // Paper notation: i = A (segment), j = B (focus), c_ij = d, lambda_j = a l_B, lambda_i = s.
  const double thi = t.theta_A, thj = t.theta_B;
  const double si = std::sin(thi), ci = std::cos(thi), sj = std::sin(thj), cj = std::cos(thj);
  // lambda_j = a l_B: recover l_B from the focus offset w - d = a l_B u_B.
  const Eigen::Vector2d w = t.g.rvec + t.g.s * t.u_A;
  const double lam_j = (w - t.d).dot(t.u_B);
  const double lam_i = t.g.s;
  const double x = t.g.rvec.x(), y = t.g.rvec.y(), r = t.g.r;
  const double yc = t.d.y();
  double f1 = yc - lam_i * si * si * si + lam_j * sj * sj * sj;
  double f2 = lam_i * si * si * ci - lam_j * sj * sj * cj;
  double f3 = 3 * lam_i * si * si * si * si * ci - 3 * lam_j * sj * sj * sj * sj * cj;
  double f4 = lam_i * si * si * si * (3 * si * si - 2) - lam_j * sj * sj * sj * (3 * sj * sj - 2);
  const double a = f1 * x + f2 * y;
  const double r1 = a / r;
  double r2 = -a * a / (r * r * r) + (f1 * f1 + f2 * f2 + f3 * x + f4 * y) / r;
  if (t.g.interior) {
    // End-middle: lambda_i follows the strain; lambda_i' by MODEL.md 12, r'' loses (lambda_i')^2/r.
    const double lam_i_p = yc * ci + lam_j * sj * sj * std::sin(thj - thi) + si * si * (x * si - y * ci);
    r2 -= lam_i_p * lam_i_p / r;
  }
  return t.d2V * r1 * r1 + t.dV * r2;
}

double appendix_affine_modulus(const std::vector<Term>& terms, const Box& box) {
  double s = 0;
  for (const Term& t : terms) s += appendix_d2U_dgamma2(t);
  return s / box.area();
}

}  // namespace phigamma
