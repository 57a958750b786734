// What the continuation engine records: samples, families and events (FORMATS.md "Family file").
#pragma once

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "continuation/path.hpp"
#include "continuation/test_functions.hpp"
#include "model/contact_network.hpp"
#include "model/packing.hpp"

namespace phigamma {

/// One state on a family. Moduli in epsilon/sigma_s^2. NaN where not computed.
struct Sample {
  double gamma = 0, phi = 0, P = 0, U = 0, Sigma = 0;
  double G = 0, G_affine = 0, G_nonaffine = 0;
  double G1 = 0, G2 = 0, G3 = 0;  ///< paper Eq. (7) from the family's fixed-P curves
  double dphi_dgamma_P = 0;       ///< from the stencil of G1..G3 (NaN without it)
  double curvature = 0;           ///< d2phi/dgamma2 at fixed P (NaN without it)
  double min_eigenvalue = 0;      ///< of the path's stability matrix
  int contacts = 0;               ///< N_c of the backbone
  int rattlers = 0;
};

/// A geometrical family met along a path.
struct FamilyRecord {
  int id = 0;
  PathKind path = PathKind::pressure;
  Network network;        ///< canonical (primary-cell gauge) backbone network
  std::string signature;  ///< signature(network)
  std::vector<Sample> samples;
  int start_event = -1, end_event = -1;
  /// d2phi/dgamma2 at fixed P near the middle of the family (pressure paths: from the exact
  /// tangents of consecutive steps; other paths: mean of the sample stencils), and its class.
  double curvature = 0;
  std::string klass = "undetermined";  ///< "upward" (> 0), "downward" (< 0) or "undetermined"
  double tau_start = 0, tau_end = 0;   ///< path parameter range
  double gamma_min = 0, gamma_max = 0, phi_min = 0, phi_max = 0, P_min = 0, P_max = 0;
  /// Fits G = G0 + eta P and G_nonaffine = G0' + eta' P over the samples (families followed in
  /// pressure, i.e. gamma paths), with standard errors; NaN otherwise.
  double G0 = 0, eta = 0, G0_err = 0, eta_err = 0;
  double G0_na = 0, eta_na = 0;
  /// Empty ranges (+inf / -inf), then widened to cover (gamma, phi, P) or another family's ranges.
  void reset_ranges() {
    gamma_min = phi_min = P_min = std::numeric_limits<double>::infinity();
    gamma_max = phi_max = P_max = -std::numeric_limits<double>::infinity();
  }
  void extend_ranges(double gamma, double phi, double P) {
    extend_ranges(gamma, gamma, phi, phi, P, P);
  }
  void extend_ranges(const FamilyRecord& o) {
    extend_ranges(o.gamma_min, o.gamma_max, o.phi_min, o.phi_max, o.P_min, o.P_max);
  }
  Packing first_state;  ///< state at the start of the family
  std::vector<Packing> sample_states;  ///< with EngineOptions::keep_sample_states: one per sample

 private:
  void extend_ranges(double g0, double g1, double f0, double f1, double p0, double p1) {
    gamma_min = std::min(gamma_min, g0);
    gamma_max = std::max(gamma_max, g1);
    phi_min = std::min(phi_min, f0);
    phi_max = std::max(phi_max, f1);
    P_min = std::min(P_min, p0);
    P_max = std::max(P_max, p1);
  }
};

/// A change of the contact network (or an instability) along a path.
struct EventRecord {
  EventKind kind = EventKind::contact_open;
  bool point = true;  ///< point change (state continuous) or jump change
  double tau = 0;     ///< path parameter at the event
  double gamma = 0, phi = 0, P = 0;                    ///< before
  double gamma_after = 0, phi_after = 0, P_after = 0;  ///< after
  double dU = 0, dSigma = 0, dG = 0, dphi = 0;
  std::vector<TermState> added, removed, retyped;
  Packing before, after;
  int family_before = -1, family_after = -1;
  /// An instability that is no fold (lambda_min > 0): the force along a slider's axis, a mode
  /// the frozen network takes for a gauge mode, passed the corrector's tolerance, so the network
  /// holds no balanced state there; the slider slides in the jump.
  bool slider_loaded = false;
};

struct PathResult {
  std::vector<FamilyRecord> families;
  std::vector<EventRecord> events;
  Packing final_state;
  bool completed = false;  ///< reached the end of the path
  /// Stopped because a jump change unjammed the packing (last event: jump with family_after
  /// -1; final_state: the relaxed unjammed state).
  bool unjammed = false;
  std::string message;     ///< why it stopped early
  long steps = 0, rejected_steps = 0, corrector_iterations = 0;
};

/// Append the families and events of `from` to `into`, renumbering family ids and the event
/// indices they refer to (used to merge the paths of a map). Counters are summed; `completed`
/// and `message` keep the first failure.
void append_path(PathResult& into, PathResult from);

}  // namespace phigamma
