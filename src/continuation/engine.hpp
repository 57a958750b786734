// The continuation engine: follow a packing along its geometrical families in (phi, gamma), locate
// every change of the contact network and tell point changes from jump changes (issue 4).
#pragma once

#include <functional>
#include <limits>
#include <vector>

#include "continuation/records.hpp"
#include "util/linear_algebra.hpp"
#include "minimize/relax.hpp"
#include "protocols/compression.hpp"
#include "model/packing.hpp"

namespace phigamma {

/// How much is computed at each sample.
enum class SampleDetail {
  basic,          ///< gamma, phi, P, U, Sigma, contacts (min_eigenvalue NaN)
  moduli,         ///< + G, G_affine, G_nonaffine, smallest eigenvalue (linear response)
  decomposition,  ///< + G1, G2, G3, (dphi/dgamma)_P and d2phi/dgamma2 (stress-dilatancy stencil)
};

struct EngineOptions {
  PathKind kind = PathKind::pressure;
  double P_target = 1e-7;   ///< pressure paths: the fixed pressure [epsilon/sigma_s^2]
  double tau_end = 1.0;     ///< end of the path parameter (gamma, or phi for gamma paths)
  /// gamma paths: stop where P reaches this value (located like an event); NaN: no such stop.
  double stop_pressure = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> sample_at;         ///< path parameters to sample at (any order)
  std::vector<double> sample_pressures;  ///< gamma paths: also sample where P crosses these
  bool sample_family_ends = true;        ///< sample at the start and end of every family
  SampleDetail detail = SampleDetail::moduli;
  bool keep_sample_states = false;  ///< also store the packing of every sample (FamilyRecord)
  /// Gamma paths with basic detail and no sample states: where a step holds many samples (>= 18),
  /// P, U and Sigma at them come from the degree-8 polynomial through nine solved states of the
  /// step (its ends and seven Chebyshev-Lobatto nodes), used only if it matches two more solved
  /// samples to 1e-10 relative; otherwise every sample is solved. (The map's compressions.)
  bool interpolate_samples = false;
  bool family_curvature = true;  ///< d2phi/dgamma2 of every family (stencil near its middle)
  double max_step = 1e-2;        ///< largest step in tau
  double min_step = 1e-14;       ///< below this a failing corrector ends the family (instability)
  double locate_tol = 1e-12;     ///< root tolerance in tau (width of the final bracket)
  double simultaneous_tol = 1e-10;  ///< roots closer than this are one event
  /// Jump changes: relax from this far past the event (in tau), after the instability of the
  /// old family, with FIRE then Newton; pressure paths then restore P_t by the paper protocol.
  double jump_offset = 1e-6;
  /// The relaxation after a jump. Just past a fold the state sits by the fold's ghost, where the
  /// forces are small but there is no stationary point: FIRE meets the Newton hand-over within a
  /// few dozen steps and Newton then crawls (5-10 iterations gaining little each). So Newton gives
  /// up after 3 slow iterations, and FIRE goes on to a 1e-3 tighter hand-over (as after any
  /// Newton failure); on the N = 6 R = 2 map the Newton time of the columns' jump relaxations
  /// goes from 1.08 s to 0.12 s. No slides along soft modes, here or in the compressions of
  /// compression() below: on the slow N = 16 paths at P = 1e-5 they let relaxations end in other
  /// minima (or the same to round-off), and the paths then met a point change with |dU| / U = 5e-10
  /// (the polish moved the state by 4e-11 along a soft mode), a sample whose recorded P was 1.2e-8
  /// off P_t, and an instability whose family the checks cannot re-solve 1e-8 before it (a slider
  /// whose gauge mode carries a growing force; README "Algorithms"). The first two are not
  /// understood yet. Fixed-gamma and fixed-phi paths relax a second time with the slides where
  /// the first relaxation ends with no stable family (see Engine::relax_after_jump).
  RelaxOptions relax = jump_relax_options();
  static RelaxOptions jump_relax_options() {
    RelaxOptions r;
    r.newton.max_slow_iterations = 3;
    r.soft_mode_slides = false;
    return r;
  }
  /// The paper protocol where a path restores P_t or re-jams: its own relaxation (Newton without
  /// the slow-iteration limit), without the soft-mode slides and without the trust-region rescue
  /// (the engine and follow_compression have fallbacks of their own where it fails).
  static CompressionOptions compression() {
    CompressionOptions c;
    c.relax.soft_mode_slides = false;
    c.trust_region_rescue = false;
    return c;
  }
  /// Dense or sparse Hessian solves and eigenvalues (automatic: sparse above kDenseDofLimit).
  LinearAlgebra linear_algebra = LinearAlgebra::automatic;
  int max_events = 100000;
  /// Progress: (tau, events so far); return false to stop.
  std::function<bool(double, int)> observer;
};

/// Follow the path from `start` (relaxed first if it is not force balanced; pressure paths are
/// first brought to P_t at the start's gamma). Never throws on physics failures: see the result.
PathResult follow_path(const Packing& start, const EngineOptions& opt);

}  // namespace phigamma
