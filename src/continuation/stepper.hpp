// The paper's way of following a path (Sec. III D): small finite steps, relaxation at every step,
// changes of the contact network classified from Delta U and the jump of the state. It exists to
// cross-check the exact engine and to reproduce the paper's method.
#pragma once

#include <functional>

#include "continuation/records.hpp"
#include "minimize/relax.hpp"
#include "model/packing.hpp"

namespace phigamma {

struct StepperOptions {
  PathKind kind = PathKind::pressure;
  double P_target = 1e-7;  ///< pressure paths
  double tau_end = 1.0;
  double step = 1e-4;      ///< fixed step in tau (gamma, or phi for gamma paths)
  /// A network change between two steps is a jump when Delta U differs from the Delta U of the
  /// last step without a change by more than jump_tol * U (paper Sec. III D: point changes have
  /// Delta U -> 0 with the step, jumps a finite Delta U). Along fixed-P paths U varies on the
  /// scale of a family, so a point change leaves |Delta U| / U ~ step / family length, ~1e-2 at
  /// step 1e-4 for N = 6, while the jumps seen there have |Delta U| / U ~ 2e-2 ... 1.
  double jump_tol = 1e-2;
  bool moduli = true;  ///< G, G_affine, G_nonaffine at every step (linear response)
  RelaxOptions relax;
  std::function<bool(double, int)> observer;  ///< (tau, events so far); false stops
};

/// Follow the path from `start` by steps. Families are the runs of steps with one backbone
/// network; each change between consecutive steps is an event placed at the later state
/// (uncertainty one step), with its kind from the network difference.
PathResult run_stepper(const Packing& start, const StepperOptions& opt);

}  // namespace phigamma
