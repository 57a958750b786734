// Random (overlapping, unrelaxed) test states and finite-difference helpers shared by the tests.
#pragma once

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include <Eigen/Core>

#include "model/affine.hpp"
#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "model/packing.hpp"
#include "model/terms.hpp"

namespace phigamma::test {

/// N particles of aspect ratio R at packing fraction phi and strain gamma, positions and angles
/// uniform at random (cores may overlap and cross): generic states for identities.
inline Packing random_state(int N, double R, double phi, double gamma, unsigned seed) {
  Packing p = make_bidisperse(N, R, 1.0, gamma);
  p.box.L = box_side_for(p, phi);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < N; ++i) {
    const double f1 = u(rng), f2 = u(rng);
    p.set_centre(i, {(f1 + gamma * f2) * p.box.L, f2 * p.box.L});
    p.set_theta(i, (2.0 * u(rng) - 1.0) * std::numbers::pi);
  }
  return p;
}

/// Active terms with a fresh exhaustive pair search (no Verlet caching: safe under any move).
inline std::vector<Term> fresh_terms(const Packing& p, bool hessian = true) {
  return active_terms(p, find_pair_images(p, 0.0, PairSearch::all_pairs), hessian);
}
inline double fresh_energy(const Packing& p) { return energy(fresh_terms(p, false)); }

/// max |a - b| / max |b|.
inline double rel_err(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = b.cwiseAbs().maxCoeff();
  return (a - b).cwiseAbs().maxCoeff() / (scale > 0 ? scale : 1.0);
}

/// Central-difference gradient of f at q.
inline Eigen::VectorXd fd_gradient(const std::function<double(const Eigen::VectorXd&)>& f,
                                   const Eigen::VectorXd& q, double h) {
  Eigen::VectorXd g(q.size());
  for (int k = 0; k < q.size(); ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    g[k] = (f(qp) - f(qm)) / (2 * h);
  }
  return g;
}

}  // namespace phigamma::test
