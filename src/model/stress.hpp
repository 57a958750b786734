// Pressure, shear stress and the Love stress tensor (MODEL.md section 7).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "model/packing.hpp"
#include "model/terms.hpp"

namespace phigamma {

/// P = -dU/dA = -(1/2A) sum V' n.d  (> 0 under compression) [epsilon / sigma_s^2].
double pressure(const std::vector<Term>& terms, const Box& box);
/// Sigma = (1/A) dU/dgamma along the affine path (MODEL.md section 7) [epsilon / sigma_s^2].
double shear_stress(const std::vector<Term>& terms, const Box& box);
/// Love tensor, pressure-positive: S = (1/2A) sum (F_B d^T + d F_B^T) with F_B = -V' n the force on
/// B. P_love = (S_xx + S_yy)/2 = P always; Sigma = -S_xy at torque balance.
Eigen::Matrix2d love_stress(const std::vector<Term>& terms, const Box& box);

/// Derivative of r of one term along the affine shear path, r_gamma = grad r . zeta'_gamma.
double r_gamma(const Term& t);

}  // namespace phigamma
