// Line searches along the force or the soft modes between chunks of FIRE.
#include "minimize/slides.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace phigamma {

namespace {

/// Expanding line search from q (energy U0) along the unit direction dir: a = 1e-7, growing by
/// `factor` while below 1, until the energy rises after having fallen; with `refine`, then the
/// vertex of the parabola through the last two downhill points and the first uphill one, if it is
/// lower still. Moves q to the lowest point found; returns whether the energy went down.
bool expanding_search(Eigen::VectorXd& q, const GradientObjective& f, const Eigen::VectorXd& dir, double U0,
                      double factor, bool refine) {
  Eigen::VectorXd gt;
  double a_prev = 0, U_prev = U0, best_a = 0, best = U0, a_up = 0, U_up = 0;
  for (double a = 1e-7; a < 1.0; a *= factor) {
    const double U = f(q + a * dir, gt);
    if (U < best) {
      a_prev = best_a;
      U_prev = best;
      best_a = a;
      best = U;
    } else if (best_a > 0) {
      a_up = a;
      U_up = U;
      break;
    }
  }
  if (best_a == 0) return false;
  if (refine && a_up > 0) {
    const double d1 = (best - U_prev) / (best_a - a_prev), d2 = (U_up - best) / (a_up - best_a);
    const double curv = (d2 - d1) / (a_up - a_prev);
    if (curv > 0) {
      const double a_v = 0.5 * (a_prev + best_a) - d1 / (2 * curv);
      if (a_v > a_prev && a_v < a_up) {
        const double U = f(q + a_v * dir, gt);
        if (U < best) best_a = a_v;
      }
    }
  }
  q += best_a * dir;
  return true;
}

}  // namespace

bool slide_along_force(Eigen::VectorXd& q, const GradientObjective& f) {
  Eigen::VectorXd g;
  const double U0 = f(q, g);
  const double gn = g.norm();
  if (!(gn > 0)) return false;
  return expanding_search(q, f, -g / gn, U0, 2.0, false);
}

bool slide_along_soft_modes(Eigen::VectorXd& q, const GradientObjective& f, const Eigen::MatrixXd& H,
                            double soft) {
  Eigen::VectorXd g;
  const double U0 = f(q, g);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
  if (es.info() != Eigen::Success) return false;
  const double cut = soft * es.eigenvalues().cwiseAbs().maxCoeff();
  Eigen::VectorXd dir = Eigen::VectorXd::Zero(q.size());
  for (Eigen::Index k = 0; k < q.size() && es.eigenvalues()[k] < cut; ++k) {
    dir -= es.eigenvectors().col(k).dot(g) * es.eigenvectors().col(k);
  }
  const double dn = dir.norm();
  if (!(dn > 0)) return false;
  return expanding_search(q, f, dir / dn, U0, 1.5, true);
}

FireResult fire_with_slides(const GradientObjective& f, Eigen::VectorXd& q, const Eigen::VectorXd& inv_m,
                            const FireOptions& fo, const DenseHessian& hessian) {
  FireResult total;
  FireOptions chunk = fo;
  chunk.max_iterations = std::min<long>(fo.max_iterations, 20000);
  while (true) {
    const FireResult fr = fire_minimize(f, q, inv_m, chunk);
    total.iterations += fr.iterations;
    total.energy = fr.energy;
    total.max_force = fr.max_force;
    total.converged = fr.converged;
    if (fr.converged || total.iterations >= fo.max_iterations || !std::isfinite(fr.energy)) return total;
    if (!(hessian && slide_along_soft_modes(q, f, hessian(q)))) slide_along_force(q, f);
  }
}

}  // namespace phigamma
