// A geometrical family as a smooth problem: the backbone contact network frozen with its
// projection states, its Newton corrector, tangent and test functions (MODEL.md section 10).
#pragma once

#include <algorithm>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "continuation/path.hpp"
#include "mechanics/gauged_sparse.hpp"
#include "util/linear_algebra.hpp"
#include "mechanics/rattlers.hpp"
#include "model/affine.hpp"
#include "model/contact_network.hpp"
#include "model/packing.hpp"
#include "model/terms.hpp"

namespace phigamma {

/// Energy, gradient and Hessian of the frozen network, restricted to the non-rattler degrees of
/// freedom, with the affine derivatives (Xi restricted too).
struct FrozenEvaluation {
  std::vector<Term> terms;   ///< frozen terms (with Hessians)
  double U = 0, P = 0, Sigma = 0;
  Eigen::VectorXd g;         ///< dU/dq on the free dofs
  Eigen::MatrixXd H;         ///< d2U/dq2 on the free dofs (dense path; empty on the sparse one)
  Eigen::SparseMatrix<double> Hs;  ///< the same, sparse path (empty on the dense one)
  AffineDerivatives affine;  ///< on all of q
  Eigen::MatrixXd Xi;        ///< n_free x 2 (shear, scaling)
  bool has_affine = false;   ///< affine and Xi are filled (always, except inside the corrector)
};

/// d(state)/d(tau) along a path: non-affine velocity on all of q (zero on rattlers), the rate of
/// ln lambda (box scale) and of gamma. The affine part is implied by the rates.
struct Tangent {
  Eigen::VectorXd v;
  double dlnlambda = 0;
  double dgamma = 0;
  double min_eigenvalue = 0;  ///< smallest non-trivial eigenvalue of the stability matrix
};

struct CorrectorResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0;  ///< max |dU/dq| on the free dofs at the end
  double pressure_error = 0;  ///< |P - P_t| / P_t for pressure paths
};

/// The frozen problem of one family.
class FrozenNetwork {
 public:
  FrozenNetwork(const Packing& p, Network backbone, FloppyParticles floppy,
                LinearAlgebra la = LinearAlgebra::automatic);
  /// The family of a (relaxed) state: backbone of the true active terms, rattlers and sliders.
  /// Terms whose overlap is below `min_overlap` times the largest overlap carry no force and are
  /// left out: minimisation leaves a rattler touching its cage with overlaps at the force
  /// tolerance, and a Newton solve on a network holding them drives them to round-off, where they
  /// neither carry force nor move (they would open and close at random along the path).
  static FrozenNetwork of_state(const Packing& p, double min_overlap = kForceFreeOverlap,
                                LinearAlgebra la = LinearAlgebra::automatic);
  /// Overlaps below this fraction of the largest overlap of a state count as carrying no force.
  static constexpr double kForceFreeOverlap = 1e-8;

  const Network& network() const { return m_network; }
  /// count_contacts(network(), shape).constraints, counted once.
  int constraints() const { return m_constraints; }
  const FloppyParticles& floppy() const { return m_floppy; }
  const std::vector<int>& free_dofs() const { return m_dofs; }
  /// Whether the solves use the sparse path (mechanics/gauged_sparse) instead of dense ones.
  bool is_sparse() const { return m_sparse; }

  FrozenEvaluation evaluate(const Packing& p) const;
  /// Newton on the frozen energy at the box of p (gamma and phi paths), or on (q, ln lambda) with
  /// P = P_t (pressure paths, the symmetric enthalpy Hessian). Updates p; `at_end` (if given)
  /// receives evaluate(p) of the final state, which the corrector has computed anyway.
  /// It stops at the round-off floor after two steps that gain nothing (next to a fold one is too
  /// few: the last digits of lambda_min there decide the fold's side), or after one below 1e-14 if
  /// `quick_floor` (states whose last digits nothing decides, such as grid samples).
  CorrectorResult correct(Packing& p, PathKind kind, double P_target, FrozenEvaluation* at_end = nullptr,
                          bool quick_floor = false) const;
  /// Tangent d/dtau (tau = gamma for pressure and phi paths, phi for gamma paths). Without
  /// `with_min_eigenvalue`, Tangent::min_eigenvalue is NaN where it would cost a decomposition of
  /// its own (most of the tangent's cost at small N).
  Tangent tangent(const Packing& p, PathKind kind, const FrozenEvaluation& e, bool with_min_eigenvalue = true) const;
  /// The mode of the smallest non-trivial eigenvalue of the stability matrix (that of
  /// stability()), where it is negative: a unit vector in (free q, ln lambda for pressure paths),
  /// returned as a Tangent with dgamma = 0 so that predict() steps along it; min_eigenvalue is
  /// its eigenvalue. Empty v where no eigenvalue is negative, and on the sparse path (not
  /// available there).
  Tangent unstable_mode(const Packing& p, PathKind kind, const FrozenEvaluation& e) const;
  /// Move p by dtau along the tangent (affine map plus non-affine displacement).
  static void predict(Packing& p, PathKind kind, const Tangent& t, double dtau);
  /// Smallest non-trivial eigenvalue of H (gamma, phi paths) or of the enthalpy Hessian
  /// K = [[H, Xi_lambda], [Xi_lambda^T, U_lambda lambda + 4 P A]] (pressure paths).
  double stability(const Packing& p, PathKind kind, const FrozenEvaluation& e) const;

 private:
  /// evaluate(p) into e, reusing its storage; the affine derivatives only if `with_affine`.
  void evaluate(const Packing& p, bool with_affine, FrozenEvaluation& e) const;
  /// Add the affine derivatives to an evaluation made without them.
  void complete(const Packing& p, FrozenEvaluation& e) const;
  Eigen::MatrixXd stability_matrix(const Packing& p, PathKind kind, const FrozenEvaluation& e,
                                   double P_target) const;
  Eigen::VectorXd without_translations(const Eigen::VectorXd& v) const;
  /// Zero modes of the stability matrix: the two translations, the sliders' axial modes and any
  /// collective floppy modes.
  int gauge_mode_count() const { return 2 + m_floppy.n_sliders + std::max(0, m_floppy.extra_zero_modes); }
  /// The translations as gauge modes of the stability matrix (a zero row for the scaling unknown
  /// of pressure paths).
  Eigen::MatrixXd translation_gauge(PathKind kind) const;
  /// The sparse counterpart: H, bordered by (Xi_lambda, U_lambda lambda + 4 P_t A) for pressure paths.
  GaugedSparseMatrix sparse_stability_matrix(const Packing& p, PathKind kind, const FrozenEvaluation& e,
                                             double P_target) const;
  Network m_network;
  int m_constraints = 0;
  FloppyParticles m_floppy;
  std::vector<int> m_dofs;
  Eigen::MatrixXd m_translations;  ///< n_free x 2, orthonormal
  bool m_sparse = false;
  bool m_all_dofs = false;  ///< m_dofs is all of q (no rattlers)
  GaugeModes m_gauge;  ///< sparse path only
};

/// Solve M x = b with the pseudo-inverse of a symmetric M after dropping the `n_zero` eigenvalues
/// of smallest magnitude (the gauge modes); also returns the smallest remaining eigenvalue.
struct GaugedSolve {
  Eigen::MatrixXd x;
  double min_eigenvalue = 0;
  Eigen::MatrixXd zero_modes;  ///< the dropped eigenvectors, one per column
};
GaugedSolve gauged_solve(const Eigen::MatrixXd& M, const Eigen::MatrixXd& b, int n_zero);
/// The same with the gauge modes given (orthonormal columns of Z, e.g. zero_modes of a nearby
/// matrix): x solves M x = b in the complement of span(Z), by one LDLT.
Eigen::MatrixXd gauged_solve(const Eigen::MatrixXd& M, const Eigen::MatrixXd& b, const Eigen::MatrixXd& Z);
/// gauged_solve(M, b, n_zero).min_eigenvalue without the solve (eigenvalues only).
double gauged_min_eigenvalue(const Eigen::MatrixXd& M, int n_zero);

}  // namespace phigamma
