// Relaxed (non-affine) linear response of a force-balanced packing: G, B and every first-order
// response to shear and compression, from the Hessian (MODEL.md section 8).
#pragma once

#include <array>

#include <Eigen/Core>

#include "util/linear_algebra.hpp"
#include "mechanics/rattlers.hpp"
#include "model/affine.hpp"
#include "model/packing.hpp"
#include "model/terms.hpp"

namespace phigamma {

/// Second derivatives of the relaxed energy U*(gamma, ln lambda) (fields of model/affine.hpp):
/// d2U* = d2U_aff - Xi^T H^+ Xi, where H^+ is the pseudo-inverse of H on the non-rattler space
/// with the two translations projected out and eigenvalues below threshold * lambda_max dropped.
/// Valid at force and torque balance.
struct LinearResponse {
  double area = 0;          ///< A = L^2
  double phi = 0;
  Eigen::Vector2d dU;       ///< dU/dgamma, dU/dln lambda (affine = relaxed at balance)
  Eigen::Matrix2d d2U_affine;
  Eigen::Matrix2d d2U_relaxed;
  /// Non-affine velocities dq/dmu = -H^+ Xi_mu on top of the affine motion (length n_dof).
  std::array<Eigen::VectorXd, 2> nonaffine_velocity;
  double min_eigenvalue = 0;   ///< smallest kept eigenvalue of Pi H Pi (non-rattler space)
  int dropped_modes = 0;       ///< eigenvalues treated as zero (beyond rattler rows)
  double xi_on_dropped = 0;    ///< max |v . Xi| over dropped modes (should be ~1e-14)

  double pressure() const { return -dU[1] / (2 * area); }
  double shear_stress() const { return dU[0] / area; }
  double G_affine() const { return d2U_affine(0, 0) / area; }
  double G() const { return d2U_relaxed(0, 0) / area; }                 ///< (dSigma/dgamma)_phi
  double G_nonaffine() const { return G_affine() - G(); }
  double dP_dgamma_phi() const { return -d2U_relaxed(1, 0) / (2 * area); }
  double dP_dlnlambda_gamma() const { return -d2U_relaxed(1, 1) / (2 * area) - 2 * pressure(); }
  double dP_dphi_gamma() const { return dP_dlnlambda_gamma() / (-2 * phi); }
  double bulk_modulus() const { return phi * dP_dphi_gamma(); }          ///< B = phi (dP/dphi)_gamma
  double dSigma_dphi_gamma() const {
    return (d2U_relaxed(0, 1) / area - 2 * shear_stress()) / (-2 * phi);
  }
  double dU_dphi_gamma() const { return dU[1] / (-2 * phi); }
  double dU_dgamma_phi() const { return dU[0]; }
  /// (dphi/dgamma)_P = -(dP/dgamma)_phi / (dP/dphi)_gamma.
  double dphi_dgamma_P() const { return -dP_dgamma_phi() / dP_dphi_gamma(); }
};

struct LinearResponseOptions {
  /// Relative eigenvalue cut for H^+. MODEL.md section 8 suggests 1e-9 lambda_max; that drops
  /// genuine quartic modes at P = 1e-7 (lambda ~ 0.08 P ~ 8e-9, carrying Xi weight), a silent
  /// 5e-5 error in G. Exact zero modes sit at ~1e-16 lambda_max, so 1e-12 separates them safely.
  double threshold = 1e-12;
  /// Dense: the pseudo-inverse above. Sparse (large N): H^+ on the complement of the translations
  /// and the sliders' axial modes (mechanics/gauged_sparse); the same for stable states, where
  /// those are the only zero modes. Unstable modes are kept there, not dropped.
  LinearAlgebra linear_algebra = LinearAlgebra::automatic;
};

/// `terms` are the active terms with Hessians; `floppy` the rattlers: their rows are dropped and
/// their terms ignored (backbone_terms), so every quantity here belongs to the load-bearing network.
LinearResponse linear_response(const Packing& p, const std::vector<Term>& terms,
                               const FloppyParticles& floppy, const LinearResponseOptions& opt = {});

}  // namespace phigamma
