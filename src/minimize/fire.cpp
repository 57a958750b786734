// FIRE: damped dynamics with velocity-force mixing and an adaptive time step.
#include "minimize/fire.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace phigamma {
namespace {

thread_local FireWork t_work;

FireResult minimize(const GradientObjective& f, Eigen::VectorXd& q, const Eigen::VectorXd& inv_mass,
                    const FireOptions& opt, const FireObserver& observer) {
  FireResult res;
  const int n = static_cast<int>(q.size());
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n), g(n);
  double dt = opt.dt0, alpha = opt.alpha0;
  int n_pos = 0;
  for (long it = 0;; ++it) {
    res.energy = f(q, g);
    res.max_force = n > 0 ? g.cwiseAbs().maxCoeff() : 0.0;
    res.iterations = it;
    if (!std::isfinite(res.energy) || !std::isfinite(res.max_force)) return res;
    if (res.max_force < opt.force_tol || res.energy < opt.energy_tol) {
      res.converged = true;
      return res;
    }
    if (it >= opt.max_iterations) return res;
    if (observer && it % 1000 == 0 && !observer(it, res.energy, res.max_force)) return res;
    const double power = -g.dot(v);
    if (power > 0) {
      const double vn = v.norm(), fn = g.norm();
      v = (1 - alpha) * v - alpha * (vn / fn) * g;
      if (++n_pos > opt.n_delay) {
        dt = std::min(dt * opt.f_inc, opt.dt_max);
        alpha *= opt.f_alpha;
      }
    } else {
      n_pos = 0;
      dt *= opt.f_dec;
      alpha = opt.alpha0;
      q -= 0.5 * dt * v;  // step back half a step (FIRE 2.0)
      v.setZero();
    }
    v -= dt * inv_mass.cwiseProduct(g);
    q += dt * v;
  }
}

}  // namespace

FireResult fire_minimize(const GradientObjective& f, Eigen::VectorXd& q, const Eigen::VectorXd& inv_mass,
                         const FireOptions& opt, const FireObserver& observer) {
  const auto t0 = std::chrono::steady_clock::now();
  const FireResult res = minimize(f, q, inv_mass, opt, observer);
  t_work.calls += 1;
  t_work.iterations += res.iterations;
  t_work.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

FireWork fire_work() { return t_work; }

}  // namespace phigamma
