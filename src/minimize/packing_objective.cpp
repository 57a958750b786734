// Packing objectives for the minimisers.
#include "minimize/packing_objective.hpp"

#include <cmath>
#include <limits>

#include "model/crossings.hpp"
#include "model/energy.hpp"
#include "model/terms.hpp"

namespace phigamma {

GradientObjective gradient_objective(const Packing& p, NeighbourList& nl) {
  // The terms' storage is kept between calls: FIRE calls this at every step.
  return [work = p, &nl, terms = std::vector<Term>()](const Eigen::VectorXd& q, Eigen::VectorXd& grad) mutable {
    work.q = q;
    active_terms(work, nl.pairs(work), false, terms);
    gradient(terms, work.n_dof(), grad);
    return energy(terms);
  };
}

HessianObjective hessian_objective(const Packing& p, NeighbourList& nl) {
  return [work = p, &nl](const Eigen::VectorXd& q) mutable {
    work.q = q;
    const auto terms = active_terms(work, nl.pairs(work), true);
    SecondOrderEvaluation e;
    e.energy = energy(terms);
    e.gradient = gradient(terms, work.n_dof());
    e.hessian = hessian_sparse(terms, work.n_dof());
    return e;
  };
}

DenseObjective dense_objective(const Packing& p, NeighbourList& nl) {
  return [work = p, &nl](const Eigen::VectorXd& q, DenseEvaluation& e) mutable {
    work.q = q;
    if (has_crossed_segments(work)) {
      e.value = std::numeric_limits<double>::infinity();
      return;
    }
    const auto terms = active_terms(work, nl.pairs(work), true);
    e.value = energy(terms);
    e.roundoff = energy_roundoff(terms, work.box.L);
    e.gradient_roundoff = gradient_roundoff(terms, work.box.L);
    e.gradient = gradient(terms, work.n_dof());
    e.hessian = hessian_dense(terms, work.n_dof());
  };
}

Eigen::MatrixXd translation_gauge(const Packing& p, int rows) {
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(rows, 2);
  const double c = 1.0 / std::sqrt(static_cast<double>(p.N()));
  for (int i = 0; i < p.N(); ++i) {
    T(p.dof_x(i), 0) = c;
    T(p.dof_y(i), 1) = c;
  }
  return T;
}

Eigen::VectorXd inverse_masses(const Packing& p) {
  Eigen::VectorXd m = Eigen::VectorXd::Ones(p.n_dof());
  for (int i = 0; i < p.N(); ++i) {
    if (p.dof_theta(i) >= 0) m[p.dof_theta(i)] = 1.0 / capsule_inertia(p.sigma[i], p.half_length[i]);
  }
  return m;
}

}  // namespace phigamma
