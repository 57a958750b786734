// Quasistatic isotropic compression to a target pressure, as in the seed paper (Sec. II), and the
// pressure ladder built on it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "minimize/relax.hpp"
#include "model/packing.hpp"

namespace phigamma {

struct CompressionOptions {
  double dphi_over_phi = 2e-3;  ///< affine compression step Delta phi / phi (paper: 2e-3)
  double pressure_tol = 1e-5;   ///< stop at |P - P_t| / P_t < pressure_tol (paper: 1e-5)
  long max_steps = 1'000'000;   ///< compression trials before giving up
  /// A trial whose relaxation fails (FIRE stalls in a very soft state just short of or past
  /// jamming) is discarded like an overshoot, the step halved (and not counted as a failure if
  /// its forces balance to 1e-4 of a pressure more than 10 % past the target: an overshoot all
  /// the same, CompressionResult::stalled_overshoots). From the
  /// (max_failed_relaxations + 1)-th such trial on, trust-region Newton (relax_trust_region)
  /// finishes the relaxation from where FIRE stopped (if trust_region_rescue), and the
  /// compression fails where it cannot.
  int max_failed_relaxations = 3;
  bool trust_region_rescue = true;
  /// Where halving reaches Delta phi / phi < 1e-15 with every trial on the far side of the target
  /// (the family ends in a fold before P_t: past it the packing unjams, or jumps to another
  /// family), the protocol goes on from the last far-side state in the other direction, at most
  /// max_turns times; without a turn it fails there.
  int max_turns = 4;
  RelaxOptions relax;
};

struct CompressionResult {
  bool converged = false;
  Packing packing;
  double pressure = 0;       ///< P of the returned packing
  double target = 0;
  long steps = 0;            ///< compression trials (accepted + rejected)
  long halvings = 0;         ///< overshoots and failed relaxations (step halved)
  int failed_relaxations = 0;  ///< trials discarded because their relaxation failed
  /// relaxations FIRE failed that trust-region Newton finished (of the start, or of trials past
  /// max_failed_relaxations: the compression failed there before)
  int rescued_relaxations = 0;
  /// unfinished trials taken as overshoots: FIRE stalled with forces balanced to 1e-4 of a
  /// pressure more than 10 % beyond the target
  int stalled_overshoots = 0;
  int turns = 0;               ///< reversals of the direction (see CompressionOptions::max_turns)
  long fire_iterations = 0;
  long newton_iterations = 0;
  double max_force = 0;      ///< max |force/torque component| of the returned packing
  std::string message;
};

/// Progress: (trial, phi, P) - return false to abort.
using CompressionObserver = std::function<bool(long, double, double)>;

/// Compress (or decompress, if it starts above the target) in affine steps of Delta phi / phi,
/// relaxing (FIRE + Newton) after each; on overshoot (or a failed relaxation, see
/// CompressionOptions) return to the previous state and halve the step, turning round where the
/// family ends before the target (CompressionOptions::max_turns); stop at |P - P_t| / P_t < tol.
/// Refuses (converged = false) a packing with crossed cores.
/// Throws std::invalid_argument for P_t <= 0.
CompressionResult compress_to_pressure(const Packing& start, double target_pressure,
                                       const CompressionOptions& opt = {},
                                       const CompressionObserver& observer = {});

/// Log-spaced targets from P_lo to P_hi inclusive (n >= 1 points; n = 1 gives {P_lo}).
std::vector<double> log_spaced(double P_lo, double P_hi, int n);

/// Successive compressions through increasing targets, each starting from the previous packing;
/// every packing is kept. Stops at the first failure (its result is the last element).
std::vector<CompressionResult> pressure_ladder(const Packing& start, const std::vector<double>& targets,
                                               const CompressionOptions& opt = {},
                                               const CompressionObserver& observer = {});

/// P of a packing as it is (no relaxation).
double pressure_of(const Packing& p);

}  // namespace phigamma
