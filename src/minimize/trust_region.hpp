// Trust-region Newton minimisation of a small dense problem, for the relaxations FIRE does not
// finish: it follows negative curvature instead of crawling past a saddle.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>

namespace phigamma {

/// Value, gradient and Hessian at x. A value of +inf marks x as inadmissible (e.g. crossed
/// segments): the step to it is rejected and the trust region shrinks.
struct DenseEvaluation {
  double value = 0;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd hessian;
  /// Round-off of value, where it is larger than eps |value| (a sum of springs whose lengths carry
  /// round-off); 0 if not known.
  double roundoff = 0;
  /// Round-off of |gradient| (Euclidean norm), 0 if not known.
  double gradient_roundoff = 0;
};
using DenseObjective = std::function<void(const Eigen::VectorXd& x, DenseEvaluation& out)>;

struct TrustRegionOptions {
  /// Converged when max |gradient| < gradient_tol and no eigenvalue of the Hessian (on the
  /// complement of the gauge modes) is below -negative_tol times the largest |eigenvalue|; the
  /// steps treat curvatures within that band as zero (regularised, never followed as negative).
  double gradient_tol = 1e-14;
  double negative_tol = 1e-12;
  int max_iterations = 5000;
  double initial_radius = 1e-3;
  double max_radius = 0.1;
  /// Largest problem it takes (dense Hessians and a full eigen-decomposition per iteration);
  /// above it, it returns at once, not converged.
  int max_size = 400;
};

struct TrustRegionResult {
  bool converged = false;
  int iterations = 0;
  double value = 0;
  double max_gradient = 0;     ///< at the x returned
  double min_eigenvalue = 0;   ///< smallest Hessian eigenvalue off the gauge modes, at the x returned
  std::string message;        ///< why it stopped, when not converged
};

/// Minimise f from x (updated in place). Each step minimises the quadratic model within the
/// trust radius exactly (eigen-decomposition of the Hessian, including the hard case, so that a
/// saddle with zero gradient is left along its most negative direction); steps are accepted when
/// the value drops by at least a tenth of the model's prediction, or, where the prediction is
/// below the round-off of the value (64 times the larger of eps |value| and the objective's
/// DenseEvaluation::roundoff), when max |gradient| drops or the gradient at the trial point is the
/// model's to a tenth, plus the round-off of the two gradients (DenseEvaluation::gradient_roundoff;
/// then the radius may grow as well). The model step ignores the gradient's components along the
/// Hessian's modes that are below their share of its round-off (gradient_roundoff / sqrt(n)): it
/// does not push rattlers and soft modes around with round-off. `gauge` holds orthonormal columns
/// of exact zero modes (e.g. translations) along which nothing moves; it may have no columns.
TrustRegionResult trust_region_minimize(const DenseObjective& f, Eigen::VectorXd& x, const Eigen::MatrixXd& gauge,
                                        const TrustRegionOptions& opt = {});

}  // namespace phigamma
