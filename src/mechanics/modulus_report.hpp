// Everything `phigamma modulus` reports for one packing (FORMATS.md).
#pragma once

#include <string>

#include "mechanics/modes.hpp"
#include "mechanics/strain_steps.hpp"
#include "model/packing.hpp"

namespace phigamma {

struct ModulusReport {
  double G = 0;            ///< linear response (dSigma/dgamma)_phi [epsilon/sigma_s^2]
  double G_numeric = 0;    ///< strain steps with re-minimisation (NaN if the network changed)
  bool numeric_valid = false;
  double numeric_step = 0;  ///< strain step used for G_numeric
  std::string numeric_message;
  double G_affine = 0;     ///< (1/A) d2U/dgamma2 along the affine path
  double G_affine_appendix = 0;  ///< the same from the corrected Appendix formulas
  double G_nonaffine = 0;  ///< G_affine - G
  double B = 0;            ///< bulk modulus phi (dP/dphi)_gamma
  double dP_dgamma = 0;    ///< (dP/dgamma)_phi, linear response
  double P = 0;            ///< of every contact (as `phigamma eval`), rattlers included
  double Sigma = 0;        ///< likewise
  /// Largest contact force |V'| on a particle counted as a rattler, and over all contacts. A
  /// rattler carries none at a stable state; where it does (a disk held by two opposite contacts
  /// at an instability), the moduli and counts are of the network without it, which is not
  /// force balanced on its own (`force_on_rattlers`).
  double rattler_force = 0;
  double max_contact_force = 0;
  bool force_on_rattlers() const { return rattler_force > 1e-9 * max_contact_force; }
  double min_eigenvalue = 0;  ///< smallest non-trivial Hessian eigenvalue of the non-rattlers
  double max_residual = 0;    ///< max |grad U| of the packing
  IsostaticCount count;
};

/// Linear response, strain steps and counting for a force-balanced packing.
ModulusReport modulus_report(const Packing& p, const StepOptions& steps = {});

}  // namespace phigamma
