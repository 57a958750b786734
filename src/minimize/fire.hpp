// FIRE minimiser (Bitzek et al., PRL 97, 170201 (2006), doi 10.1103/PhysRevLett.97.170201).
#pragma once

#include <functional>

#include <Eigen/Core>

namespace phigamma {

/// Objective for first-order minimisers: returns U(q) and writes dU/dq into grad.
using GradientObjective = std::function<double(const Eigen::VectorXd& q, Eigen::VectorXd& grad)>;

/// FIRE parameters (defaults of Bitzek et al. 2006, in units m = 1, sigma_s = 1, epsilon = 1) and
/// stopping rule. Time step: the stiffest contact mode has omega^2 ~ 2 z eps/sigma^2 / m ~ 8, so
/// dt_max = 0.5 keeps the semi-implicit Euler step stable while dt0 = 0.05 starts safely.
struct FireOptions {
  double dt0 = 0.05;           ///< initial time step [sqrt(m sigma^2/epsilon)]
  double dt_max = 0.5;         ///< largest time step
  double f_inc = 1.1;          ///< time-step growth after n_delay downhill steps
  double f_dec = 0.5;          ///< time-step cut on an uphill step
  double alpha0 = 0.1;         ///< initial velocity-force mixing
  double f_alpha = 0.99;       ///< mixing decay
  int n_delay = 5;             ///< downhill steps before dt may grow
  /// Converged when max |dU/dq component| < force_tol [epsilon/sigma_s] ...
  double force_tol = 1e-14;
  /// ... or when U < energy_tol [epsilon]: an unjammed state whose overlaps are vanishing
  /// (the caller passes N * 1e-20: below it P is far below any target pressure >= 1e-9).
  double energy_tol = 0.0;
  long max_iterations = 2'000'000;
};

struct FireResult {
  bool converged = false;
  long iterations = 0;
  double energy = 0;
  double max_force = 0;  ///< max |dU/dq| component at the end
};

/// Optional progress callback: (iteration, energy, max force); return false to stop early.
using FireObserver = std::function<bool(long, double, double)>;

/// Minimise from q (updated in place). inv_mass holds 1/m for each degree of freedom (1/I for
/// angles). Semi-implicit Euler with the FIRE 2.0 half-step correction on uphill moves
/// (Guenole et al., Comput. Mater. Sci. 175, 109584 (2020)).
FireResult fire_minimize(const GradientObjective& f, Eigen::VectorXd& q, const Eigen::VectorXd& inv_mass,
                         const FireOptions& opt, const FireObserver& observer = {});

/// FIRE work done on the calling thread so far: calls of fire_minimize, their iterations
/// (FireResult::iterations summed; a call evaluates the gradient once more than that) and the
/// wall time spent inside them. Benchmarks difference two readings to tell how much of a
/// computation is FIRE (bench_map).
struct FireWork {
  long calls = 0;
  long iterations = 0;
  double seconds = 0;
};
FireWork fire_work();

}  // namespace phigamma
