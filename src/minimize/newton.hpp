// Newton refinement with the analytic Hessian, to force balance at the level of round-off.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace phigamma {

/// Energy, gradient and Hessian at q.
struct SecondOrderEvaluation {
  double energy = 0;
  Eigen::VectorXd gradient;
  Eigen::SparseMatrix<double> hessian;
};
using HessianObjective = std::function<SecondOrderEvaluation(const Eigen::VectorXd& q)>;

struct NewtonOptions {
  double force_tol = 1e-14;     ///< converged when max |dU/dq| < force_tol [epsilon/sigma_s]
  int max_iterations = 60;
  /// Steps solve (H + mu I) dq = -grad U with mu = shift * max |H_ii|: a Levenberg-Marquardt step
  /// that leaves the exact zero modes (translations, rattlers, sliders: grad U has no weight on
  /// them) essentially untouched and converges like Newton on the rest. The inertia of the LDLT
  /// factorisation tells whether H has a negative eigenvalue below -mu.
  double shift = 1e-12;
  /// Dense LDLT up to this many degrees of freedom, sparse (simplicial) LDLT above.
  int dense_limit = 200;
  /// Give up (not converged) after this many consecutive iterations that each reduced max |dU/dq|
  /// by less than half: Newton is not in its quadratic regime (e.g. next to the ghost of a fold,
  /// where there is no stationary point to converge to). 0: never.
  int max_slow_iterations = 0;
};

struct NewtonResult {
  bool converged = false;
  int iterations = 0;
  double energy = 0;
  double max_force = 0;  ///< final max |dU/dq| (the residual)
  /// Whether the Hessian at the end has no eigenvalue below -mu (inertia of the factorisation).
  bool is_minimum = true;
  std::string message;  ///< why it stopped, when not converged
};

/// Newton iterations q <- q - H^+ grad U with backtracking on |grad U|. Updates q in place.
/// Non-convergence (stagnation, iteration limit, saddle) is reported in the result, never thrown.
NewtonResult newton_minimize(const HessianObjective& f, Eigen::VectorXd& q, const NewtonOptions& opt);

/// Solve H x = b on the complement of the near-zero modes of a symmetric H (pseudo-inverse), and
/// report the smallest eigenvalue outside the zero modes. Dense; for moderate sizes.
struct PseudoInverseSolve {
  Eigen::VectorXd x;
  double min_eigenvalue = 0;  ///< smallest eigenvalue with |lambda| > threshold (may be < 0)
  int zero_modes = 0;
};
PseudoInverseSolve pseudo_inverse_solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& b,
                                        double threshold);

}  // namespace phigamma
