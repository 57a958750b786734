// Objectives (energy, gradient, Hessian at fixed box) and FIRE masses for a packing.
#pragma once

#include <Eigen/Core>

#include "minimize/fire.hpp"
#include "minimize/newton.hpp"
#include "minimize/trust_region.hpp"
#include "model/neighbour_list.hpp"
#include "model/packing.hpp"

namespace phigamma {

/// U(q) and grad U at the box, sizes and shape of `p` (the coordinates of p are not used).
/// The neighbour list is shared and refreshed as q moves. Both must outlive the objective.
GradientObjective gradient_objective(const Packing& p, NeighbourList& nl);
HessianObjective hessian_objective(const Packing& p, NeighbourList& nl);
/// U, grad U and the dense Hessian, +inf where segments cross (the trust-region relaxation).
DenseObjective dense_objective(const Packing& p, NeighbourList& nl);

/// The two translations of p's centres as orthonormal columns with `rows` >= p.n_dof() rows (the
/// rows past n_dof, e.g. a box coordinate, are zero): exact zero modes of the energy.
Eigen::MatrixXd translation_gauge(const Packing& p, int rows);

/// 1/m per degree of freedom: m = 1 for translations, the uniform-capsule moment of inertia
/// (capsule_inertia, MODEL.md section 1) for angles. Changes the FIRE path, not the minimum.
Eigen::VectorXd inverse_masses(const Packing& p);

}  // namespace phigamma
