// Relaxed derivatives by finite deformation steps with re-minimisation: the paper's definition of
// G = dSigma/dgamma, and the cross-check of every linear response (MODEL.md section 8).
#pragma once

#include <string>

#include "minimize/newton.hpp"
#include "model/affine.hpp"
#include "model/packing.hpp"

namespace phigamma {

struct StepOptions {
  /// Largest step in the field parameter (gamma, or ln lambda). MODEL.md: 1e-5 ... 1e-4.
  double delta = 1e-4;
  /// The step actually used is min(delta, margin_fraction * margin), where margin is the
  /// first-order distance to the next contact change (network_margin): at low pressure the
  /// overlaps, and so the margins, are ~P, far below 1e-5.
  double margin_fraction = 0.1;
  int attempts = 4;  ///< step divided by 4 after a network change, this many tries in all
  NewtonOptions newton;
};

/// Relaxed derivatives along one field at fixed other field, from steps +/-delta, +/-2 delta
/// combined as (4 D(delta) - D(2 delta)) / 3.
struct StepDerivatives {
  bool valid = false;              ///< relaxations converged and the network never changed
  bool network_unchanged = false;   ///< of the backbone (terms between non-rattlers)
  double dU = 0, dP = 0, dSigma = 0;  ///< dU/dmu, dP/dmu, dSigma/dmu (relaxed)
  double d2U = 0;                  ///< second derivative of U (round-off limited, MODEL.md 8)
  double max_residual = 0;         ///< largest max|grad U| of the relaxed step states
  double delta = 0;                ///< the step used
  std::string message;
};

/// `relaxed` must be force balanced. field_shear: steps in gamma at fixed phi (G_numeric =
/// dSigma); field_scaling: steps in ln lambda at fixed gamma (dP/dphi = dP / (-2 phi)).
StepDerivatives step_derivatives(const Packing& relaxed, int field, const StepOptions& opt = {});

}  // namespace phigamma
