// Affine deformations (simple shear, isotropic compression) and the energy derivatives along them.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "model/packing.hpp"
#include "model/terms.hpp"

namespace phigamma {

/// Finite affine simple shear by dgamma (MODEL.md section 6): x += dgamma y, gamma += dgamma and
/// theta -> theta + wrap(atan2(sin theta, cos theta + dgamma sin theta) - theta), the branch-continuous
/// form of the paper's theta' = arccot(cot theta + dgamma) (paper Eqs. 3-4).
void apply_shear(Packing& p, double dgamma);
/// Isotropic affine compression by a factor lambda: r -> lambda r, L -> lambda L, angles fixed.
void apply_scaling(Packing& p, double lambda);
/// Affine rescaling to packing fraction phi.
void scale_to_phi(Packing& p, double phi);

/// The two affine deformation fields: mu_0 = gamma (simple shear), mu_1 = ln lambda (isotropic
/// scaling; dA/dln lambda = 2A, dphi/dln lambda = -2 phi).
enum Field : int { field_shear = 0, field_scaling = 1 };

/// Energy derivatives along the affine paths (MODEL.md sections 6 and 8), at fixed image indices:
/// dU[mu] = dU/dmu, d2U(mu, nu) = d2U/dmu dnu, Xi[mu] = grad_q (dU/dmu|aff), so that
/// d2U/dq dmu = Xi[mu] in coordinates that move affinely with the box. These give Sigma = dU[0]/A,
/// P = -dU[1]/(2A), G_affine = d2U(0,0)/A, and with the Hessian every relaxed linear response.
struct AffineDerivatives {
  Eigen::Vector2d dU = Eigen::Vector2d::Zero();
  Eigen::Matrix2d d2U = Eigen::Matrix2d::Zero();
  std::array<Eigen::VectorXd, 2> Xi;
};

/// Terms must carry Hessians if want_xi or second derivatives are needed (always requested here).
AffineDerivatives affine_derivatives(const std::vector<Term>& terms, int n_dof);
/// The same into `out` (the Xi vectors are reused: no allocation when they have length n_dof).
void affine_derivatives(const std::vector<Term>& terms, int n_dof, AffineDerivatives& out);

/// Per-term path derivatives r_mu and r_mu_nu (exposed for tests and event prediction).
struct TermPathDerivatives {
  Eigen::Vector2d r1;  ///< dr/dmu
  Eigen::Matrix2d r2;  ///< d2r/dmu dnu
};
TermPathDerivatives term_path_derivatives(const Term& t);

/// The local velocity zeta' = dzeta/dmu of a term along field mu.
Vec4 zeta_velocity(const Term& t, int field);

}  // namespace phigamma
