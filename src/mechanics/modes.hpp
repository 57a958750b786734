// Vibrational modes of a packing: eigen-decomposition of the mass-weighted Hessian, per-mode
// classification, quartic modes and isostatic counting (MODEL.md section 9, paper Sec. II).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "mechanics/rattlers.hpp"
#include "model/packing.hpp"
#include "model/terms.hpp"

namespace phigamma {

enum class ModeKind { translation, rattler, slider, zero, quartic, normal };
std::string to_string(ModeKind k);

/// Isostatic counting: N_c = N_c^0 - N_q with N_c^0 = d_f N' - d + 1, N' = N - N_r - N_s / 3.
struct IsostaticCount {
  int contacts = 0;       ///< N_c between non-rattlers (an end-end pair of coincident terms counts once)
  int rattlers = 0;       ///< N_r
  int sliders = 0;        ///< N_s
  int quartic_modes = 0;  ///< N_q = nullity(H_s on the non-rattler space) - 2 - N_s
  int expected = 0;       ///< N_c^0 - N_q
  int n_c0 = 0;           ///< N_c^0 = d_f (N - N_r) - N_s - d + 1
  bool is_isostatic() const { return contacts == expected; }
};

/// Modes of the dynamical matrix D = M^-1/2 H M^-1/2 (m = 1 for translations, the capsule moment
/// of inertia for angles, as FIRE uses). Eigenvectors are columns, normalised in the M^1/2-weighted
/// coordinates; eigenvalues ascending.
struct ModeAnalysis {
  Eigen::VectorXd eigenvalues;
  Eigen::MatrixXd eigenvectors;
  std::vector<ModeKind> kind;
  /// v^T H_s v / v^T H v (in mass-weighted form): the share of a mode's curvature carried by the
  /// stiffness matrix; ~0 for quartic modes, whose curvature comes from the stress matrix (~P).
  Eigen::VectorXd stiffness_fraction;
  FloppyParticles floppy;
  IsostaticCount count;
};

struct ModeOptions {
  double zero_threshold = 1e-12;  ///< |lambda| < zero_threshold * lambda_max is a zero mode (see RattlerOptions)
};

/// `terms` are the active terms with Hessians of p.
ModeAnalysis analyse_modes(const Packing& p, const std::vector<Term>& terms, const ModeOptions& opt = {});

/// Only the counting (N_q from the stiffness matrix), without the full mode decomposition.
IsostaticCount isostatic_count(const Packing& p, const std::vector<Term>& terms,
                               const FloppyParticles& floppy, double zero_threshold = 1e-12);

}  // namespace phigamma
