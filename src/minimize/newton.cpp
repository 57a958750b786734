// Newton minimisation with pseudo-inverse (dense) or shifted LDLT (sparse) steps.
#include "minimize/newton.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

#include "util/sparse_eigen.hpp"

namespace phigamma {

PseudoInverseSolve pseudo_inverse_solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& b,
                                        double threshold) {
  PseudoInverseSolve out;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
  const Eigen::VectorXd& lam = es.eigenvalues();
  const double tau = threshold * std::max(lam.cwiseAbs().maxCoeff(), 1e-300);
  const Eigen::VectorXd c = es.eigenvectors().transpose() * b;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(lam.size());
  out.min_eigenvalue = std::numeric_limits<double>::infinity();
  for (int k = 0; k < lam.size(); ++k) {
    if (std::abs(lam[k]) <= tau) {
      ++out.zero_modes;
      continue;
    }
    y[k] = c[k] / lam[k];
    out.min_eigenvalue = std::min(out.min_eigenvalue, lam[k]);
  }
  out.x = es.eigenvectors() * y;
  return out;
}

namespace {

/// Round-off floor of a gradient evaluated at q with Hessian H: eps max |q| max |H_ii|.
double gradient_floor(const Eigen::VectorXd& q, const Eigen::SparseMatrix<double>& H) {
  if (q.size() == 0) return 0.0;
  return std::numeric_limits<double>::epsilon() * q.cwiseAbs().maxCoeff() * H.diagonal().cwiseAbs().maxCoeff();
}

struct Step {
  Eigen::VectorXd dq;
  bool is_minimum = true;
  bool ok = true;
};

/// The exact pseudo-inverse step (dense): drops every zero mode, for when the shifted LDLT step
/// is spoiled by gradient weight on one (1/mu amplification of round-off).
Step pseudo_inverse_step(const SecondOrderEvaluation& e, const NewtonOptions& opt) {
  Step s;
  const PseudoInverseSolve pi = pseudo_inverse_solve(Eigen::MatrixXd(e.hessian), -e.gradient, 1e-12);
  s.dq = pi.x;
  s.is_minimum = pi.min_eigenvalue > -opt.shift;
  s.ok = s.dq.allFinite();
  return s;
}

Step newton_step(const SecondOrderEvaluation& e, const NewtonOptions& opt) {
  Step s;
  const int n = static_cast<int>(e.gradient.size());
  const double mu = opt.shift * max_abs_diagonal(e.hessian);
  if (n <= opt.dense_limit) {
    Eigen::MatrixXd A(e.hessian);
    A.diagonal().array() += mu;
    Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
    if (ldlt.info() != Eigen::Success) {
      s.ok = false;
      return s;
    }
    s.is_minimum = (ldlt.vectorD().array() > 0).all();
    s.dq = ldlt.solve(-e.gradient);
  } else {
    Eigen::SparseMatrix<double> A = e.hessian;
    for (int k = 0; k < n; ++k) A.coeffRef(k, k) += mu;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    if (ldlt.info() != Eigen::Success) {
      s.ok = false;
      return s;
    }
    s.is_minimum = (ldlt.vectorD().array() > 0).all();
    s.dq = ldlt.solve(-e.gradient);
  }
  s.ok = s.dq.allFinite();
  return s;
}

}  // namespace

NewtonResult newton_minimize(const HessianObjective& f, Eigen::VectorXd& q, const NewtonOptions& opt) {
  NewtonResult res;
  SecondOrderEvaluation e = f(q);
  auto max_abs = [](const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; };
  res.energy = e.energy;
  res.max_force = max_abs(e.gradient);
  int slow = 0;
  for (int it = 0;; ++it) {
    res.iterations = it;
    if (!std::isfinite(res.max_force)) {
      res.message = "non-finite gradient";
      return res;
    }
    if (res.max_force < opt.force_tol) {
      // Check the curvature at the converged point too.
      res.is_minimum = newton_step(e, opt).is_minimum;
      res.converged = true;
      return res;
    }
    if (it >= opt.max_iterations) {
      res.message = "iteration limit reached";
      return res;
    }
    Step s = newton_step(e, opt);
    res.is_minimum = s.is_minimum;
    if (!s.ok) {
      res.message = "linear solve failed";
      return res;
    }
    // Backtracking on the gradient norm: the Newton step is exact for the piecewise-quadratic
    // energy away from contact changes, so alpha = 1 is almost always accepted. If no step is
    // accepted, retry once with the exact pseudo-inverse step (small systems).
    const double g0 = e.gradient.norm();
    bool accepted = false;
    for (int pass = 0; pass < 2 && !accepted; ++pass) {
      if (pass == 1) {
        if (static_cast<int>(q.size()) > 3 * opt.dense_limit) break;
        s = pseudo_inverse_step(e, opt);
        if (!s.ok) break;
      }
      for (double alpha = 1.0; alpha > 1e-4; alpha *= 0.5) {
        const Eigen::VectorXd trial = q + alpha * s.dq;
        SecondOrderEvaluation et = f(trial);
        if (et.gradient.norm() < g0) {
          q = trial;
          e = std::move(et);
          accepted = true;
          break;
        }
      }
    }
    const double force_before = res.max_force;
    res.energy = e.energy;
    res.max_force = max_abs(e.gradient);
    slow = res.max_force > 0.5 * force_before ? slow + 1 : 0;
    if (accepted && opt.max_slow_iterations > 0 && slow >= opt.max_slow_iterations &&
        !(res.max_force < opt.force_tol)) {
      res.message = "no quadratic convergence (" + std::to_string(slow) + " slow iterations)";
      res.is_minimum = s.is_minimum;
      return res;
    }
    if (!accepted) {
      // No step lowers |grad U| any more: at the round-off floor of the gradient, the change a
      // one-ulp move of the coordinates makes, ~eps max |q| max |H_ii| (N = 64 circulo-lines,
      // box side ~10: 1.3e-14 measured, above force_tol), the state is as balanced as it can be.
      res.converged = res.max_force < std::max(opt.force_tol, gradient_floor(q, e.hessian));
      res.message = res.converged ? "" : "stagnated at the round-off floor or off a minimum";
      res.is_minimum = newton_step(e, opt).is_minimum;
      return res;
    }
  }
}

}  // namespace phigamma
