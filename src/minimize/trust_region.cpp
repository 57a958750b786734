// Trust-region Newton with the exact solution of the model problem (More and Sorensen's method,
// by eigen-decomposition: the problems here have at most a few hundred unknowns).
#include "minimize/trust_region.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

namespace phigamma {
namespace {

/// Orthonormal basis of the complement of the (orthonormal) columns of gauge in R^n.
Eigen::MatrixXd complement_basis(const Eigen::MatrixXd& gauge, int n) {
  if (gauge.cols() == 0) return Eigen::MatrixXd::Identity(n, n);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(gauge);
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, n);
  return Q.rightCols(n - gauge.cols());
}

/// The minimiser of gt.c + sum_i lam_i c_i^2 / 2 over |c| <= radius, in the eigenbasis of the
/// model Hessian (lam ascending, gt the gradient's components): c_i = -gt_i / (lam_i + mu) with the
/// smallest mu >= 0 that fits, and lam_i + mu >= tiny. A mode of curvature ~0 that carries
/// gradient (a nearly flat valley) is followed up to the radius; one without gradient (an exact
/// zero mode, e.g. a rattler) takes no step unless its curvature is negative.
Eigen::VectorXd model_step(const Eigen::VectorXd& lam, const Eigen::VectorXd& gt, double radius, double tiny) {
  const Eigen::Index m = lam.size();
  auto coefficients = [&](double mu) {
    Eigen::VectorXd c(m);
    for (Eigen::Index i = 0; i < m; ++i) c[i] = -gt[i] / (lam[i] + mu);
    return c;
  };
  if (lam[0] > tiny) {  // positive definite: the Newton step, if it fits
    Eigen::VectorXd c = coefficients(0.0);
    if (c.norm() <= radius) return c;
  }
  const double lo = std::max(0.0, -lam[0]) + tiny;
  Eigen::VectorXd c = coefficients(lo);
  if (c.norm() <= radius) {
    // The hard case: the gradient has (almost) no weight on the lowest mode, so the boundary is
    // reached along that mode (downhill, if the gradient has a sign there).
    if (lam[0] < -tiny) {
      const double rest = c.tail(m - 1).squaredNorm();
      c[0] = (gt[0] > 0 ? -1.0 : 1.0) * std::sqrt(radius * radius - rest);
    }
    return c;
  }
  // |c(mu)| decreases with mu; at hi every |c_i| <= |gt_i| radius / |gt|.
  double a = lo, b = lo + gt.norm() / radius;
  for (int it = 0; it < 200; ++it) {
    const double mid = a > 0 ? std::sqrt(a * b) : 0.5 * (a + b);
    const double norm = coefficients(mid).norm();
    if (norm > radius) {
      a = mid;
    } else {
      b = mid;
      if (norm >= 0.99 * radius) break;
    }
  }
  return coefficients(b);
}

}  // namespace

TrustRegionResult trust_region_minimize(const DenseObjective& f, Eigen::VectorXd& x, const Eigen::MatrixXd& gauge,
                                        const TrustRegionOptions& opt) {
  TrustRegionResult res;
  const int n = static_cast<int>(x.size());
  if (n > opt.max_size) {
    res.message = "too many degrees of freedom (" + std::to_string(n) + " > " + std::to_string(opt.max_size) + ")";
    return res;
  }
  const Eigen::MatrixXd B = complement_basis(gauge, n);
  DenseEvaluation e, trial;
  f(x, e);
  res.value = e.value;
  if (!std::isfinite(e.value)) {
    res.message = "the start is inadmissible";
    return res;
  }
  constexpr double eps = std::numeric_limits<double>::epsilon();
  double radius = opt.initial_radius;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
  // Every exit is at the top, so that the result's gradient and curvature are those of the x returned.
  for (res.iterations = 0;; ++res.iterations) {
    const Eigen::MatrixXd Hr = B.transpose() * e.hessian * B;
    const Eigen::VectorXd gr = B.transpose() * e.gradient;
    es.compute(Hr);
    const Eigen::VectorXd& lam = es.eigenvalues();
    const double lmax = std::max(lam.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
    res.max_gradient = e.gradient.cwiseAbs().maxCoeff();
    res.min_eigenvalue = lam[0];
    if (res.max_gradient < opt.gradient_tol && lam[0] >= -opt.negative_tol * lmax) {
      res.converged = true;
      return res;
    }
    if (!(radius > 1e-3 * eps * (1 + x.norm()))) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "the trust region collapsed (max |gradient| %.1e)", res.max_gradient);
      res.message = buf;
      return res;
    }
    if (res.iterations == opt.max_iterations) {
      res.message = "no convergence within " + std::to_string(opt.max_iterations) + " trust-region iterations";
      return res;
    }
    // The gradient's components along the modes, with those below their share of its round-off
    // set to zero: a step does not chase round-off. (Along the zero modes of rattlers, as flat as
    // a slider's axis, it would move as far as the slider, into their cages.)
    Eigen::VectorXd gt = es.eigenvectors().transpose() * gr;
    const double mode_noise = e.gradient_roundoff / std::sqrt(static_cast<double>(gt.size()));
    for (Eigen::Index i = 0; i < gt.size(); ++i) {
      if (std::abs(gt[i]) < mode_noise) gt[i] = 0;
    }
    const Eigen::VectorXd c = model_step(lam, gt, radius, opt.negative_tol * lmax);
    const Eigen::VectorXd pr = es.eigenvectors() * c;
    const double predicted = -(gr.dot(pr) + 0.5 * pr.dot(Hr * pr));
    const double step = pr.norm();
    // The step is formed on its own and then added: `x + B * pr` would accumulate the product
    // into a copy of x, rounding every partial sum at the size of the coordinates. At N = 128
    // (coordinates ~16, 381 columns of B) that put up to 7 ulps (2.5e-14) of error on the trial
    // coordinates, a gradient error of ~2e-13, and the trust region could not finish a slide.
    const Eigen::VectorXd dx = B * pr;
    const Eigen::VectorXd xt = x + dx;
    f(xt, trial);
    bool accept = false;
    double rho = 0;
    if (std::isfinite(trial.value)) {
      const double actual = e.value - trial.value;
      const double noise =
          64 * std::max({eps * std::abs(e.value), eps * std::abs(trial.value), e.roundoff, trial.roundoff});
      if (predicted > noise) {
        rho = actual / predicted;
        accept = rho >= 0.1;
      } else {
        // The model's gain is round-off: judge by the gradient, whose round-off is far smaller.
        // A step is good if max |gradient| drops (as Newton would judge it), or if the gradient
        // at the trial point is the model's (to a tenth of the gradient): then the model holds
        // and the radius may grow, which lets a state creep along a valley too flat for its
        // energy drop to be seen (a slider under a residual force of 3e-12 at curvature 2e-12).
        // "The model's" allows for the round-off of both gradients: where the force left is at
        // that floor (N = 64: a slider pushed by 2.4e-14 against a contact 1e-8 away, gradients
        // carrying ~3e-14), a mismatch of a tenth of the gradient is round-off alone.
        const Eigen::VectorXd model_gradient = gr + Hr * pr;
        const double mismatch = (B.transpose() * trial.gradient - model_gradient).norm();
        const bool model_holds =
            mismatch <= 0.1 * gr.norm() + e.gradient_roundoff + trial.gradient_roundoff;
        accept = actual >= -noise && (trial.gradient.cwiseAbs().maxCoeff() < res.max_gradient || model_holds);
        rho = !accept ? 0.0 : model_holds ? 1.0 : 0.5;
      }
    }
    if (!accept || rho < 0.25) {
      radius = 0.25 * step;
    } else if (rho > 0.75 && step > 0.99 * radius) {
      radius = std::min(2 * radius, opt.max_radius);
    }
    if (accept) {
      x = xt;
      std::swap(e, trial);
      res.value = e.value;
    }
  }
}

}  // namespace phigamma
