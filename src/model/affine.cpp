// Affine maps of a packing and energy derivatives along them.
#include "model/affine.hpp"

#include <cmath>
#include <numbers>

#include "model/energy.hpp"

namespace phigamma {

void apply_shear(Packing& p, double dgamma) {
  for (int i = 0; i < p.N(); ++i) {
    p.q[p.dof_x(i)] += dgamma * p.q[p.dof_y(i)];
    if (p.shape == Shape::disk) continue;
    const double th = p.theta(i);
    double dth = std::atan2(std::sin(th), std::cos(th) + dgamma * std::sin(th)) - th;
    dth = std::remainder(dth, 2.0 * std::numbers::pi);  // wrap to [-pi, pi]
    p.set_theta(i, th + dth);
  }
  p.box.gamma += dgamma;
}

void apply_scaling(Packing& p, double lambda) {
  for (int i = 0; i < p.N(); ++i) {
    p.q[p.dof_x(i)] *= lambda;
    p.q[p.dof_y(i)] *= lambda;
  }
  p.box.L *= lambda;
}

void scale_to_phi(Packing& p, double phi) { apply_scaling(p, std::sqrt(packing_fraction(p) / phi)); }

Vec4 zeta_velocity(const Term& t, int field) {
  if (field == field_shear) {
    const double sA = t.u_A.y(), sB = t.u_B.y();
    return {t.d.y(), 0.0, -sA * sA, -sB * sB};
  }
  return {t.d.x(), t.d.y(), 0.0, 0.0};
}

namespace {

/// Second derivative of zeta along fields (mu, nu) (MODEL.md section 6; shear and scaling commute).
Vec4 zeta_acceleration(const Term& t, int mu, int nu) {
  if (mu == field_shear && nu == field_shear) {
    const double sA = t.u_A.y(), sB = t.u_B.y();
    const double s2A = 2 * t.u_A.x() * sA, s2B = 2 * t.u_B.x() * sB;  // sin 2 theta
    return {0.0, 0.0, s2A * sA * sA, s2B * sB * sB};
  }
  if (mu == field_scaling && nu == field_scaling) return {t.d.x(), t.d.y(), 0.0, 0.0};
  return {t.d.y(), 0.0, 0.0, 0.0};
}

/// M^T grad r with M = d zeta' / d zeta.
Vec4 velocity_jacobian_T(const Term& t, int field) {
  const Vec4& g = t.g.grad;
  if (field == field_shear) {
    return {0.0, g[0], -2 * t.u_A.x() * t.u_A.y() * g[2], -2 * t.u_B.x() * t.u_B.y() * g[3]};
  }
  return {g[0], g[1], 0.0, 0.0};
}

}  // namespace

TermPathDerivatives term_path_derivatives(const Term& t) {
  TermPathDerivatives out;
  const Vec4 z[2] = {zeta_velocity(t, 0), zeta_velocity(t, 1)};
  for (int mu = 0; mu < 2; ++mu) {
    out.r1[mu] = t.g.grad.dot(z[mu]);
    for (int nu = 0; nu < 2; ++nu) {
      out.r2(mu, nu) = z[mu].dot(t.g.hess * z[nu]) + t.g.grad.dot(zeta_acceleration(t, mu, nu));
    }
  }
  return out;
}

AffineDerivatives affine_derivatives(const std::vector<Term>& terms, int n_dof) {
  AffineDerivatives out;
  affine_derivatives(terms, n_dof, out);
  return out;
}

void affine_derivatives(const std::vector<Term>& terms, int n_dof, AffineDerivatives& out) {
  out.dU.setZero();
  out.d2U.setZero();
  out.Xi[0].setZero(n_dof);
  out.Xi[1].setZero(n_dof);
  for (const Term& t : terms) {
    const TermPathDerivatives r = term_path_derivatives(t);
    out.dU += t.dV * r.r1;
    out.d2U += t.d2V * r.r1 * r.r1.transpose() + t.dV * r.r2;
    for (int mu = 0; mu < 2; ++mu) {
      const Vec4 xi = t.d2V * r.r1[mu] * t.g.grad +
                      t.dV * (t.g.hess * zeta_velocity(t, mu) + velocity_jacobian_T(t, mu));
      scatter_add(t, xi, out.Xi[mu]);
    }
  }
}

}  // namespace phigamma
