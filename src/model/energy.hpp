// Energy, gradient and Hessian of a set of evaluated terms (MODEL.md sections 3-4).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "model/terms.hpp"

namespace phigamma {

/// U = sum over terms of V(r) [epsilon].
double energy(const std::vector<Term>& terms);
/// The round-off of energy(terms) for distances measured in a box of side L: each r carries an
/// error of ~eps L, so each V one of ~|V'| eps L, far above eps U when the overlaps are small
/// (V ~ delta^2, V' ~ delta: at U = 5e-11, N = 6, ~1e-21 against eps U = 1e-26).
double energy_roundoff(const std::vector<Term>& terms, double L);
/// The round-off of |gradient(terms)| (Euclidean norm) for the same reason: the error ~V'' eps L
/// of each V' along dr/dq, summed in quadrature over the terms: the floor of |gradient| near force
/// balance (N = 64, R = 1.5, L = 11.7: ~3e-14; a force tolerance of 1e-14 is per component).
double gradient_roundoff(const std::vector<Term>& terms, double L);
/// dU/dq (length n_dof): minus the forces and torques.
Eigen::VectorXd gradient(const std::vector<Term>& terms, int n_dof);
/// The same into g (resized to n_dof; no allocation when it already has that size).
void gradient(const std::vector<Term>& terms, int n_dof, Eigen::VectorXd& g);

/// Which part of the Hessian to assemble (MODEL.md section 9): H = H_s + H_p with the stiffness
/// matrix H_s = sum V'' grad r grad r^T and the stress matrix H_p = sum V' Hess r.
enum class HessianPart { full, stiffness, stress };

/// d2U/dq2, dense (terms must have been evaluated with their Hessians).
Eigen::MatrixXd hessian_dense(const std::vector<Term>& terms, int n_dof,
                              HessianPart part = HessianPart::full);
/// The same into H (resized to n_dof x n_dof; no allocation when it already has that size).
void hessian_dense(const std::vector<Term>& terms, int n_dof, HessianPart part, Eigen::MatrixXd& H);
/// d2U/dq2 as a sparse matrix (both triangles).
Eigen::SparseMatrix<double> hessian_sparse(const std::vector<Term>& terms, int n_dof,
                                           HessianPart part = HessianPart::full);

/// The local-to-global map of one term: zeta = (d_x, d_y, theta_A, theta_B) depends on q through
/// at most six entries (zeta index, global dof, coefficient), MODEL.md section 4.
struct ScatterEntry {
  int zeta;
  int dof;
  double coeff;
};
int scatter_entries(const Term& t, std::array<ScatterEntry, 6>& out);

/// Add the local vector v (in zeta) of a term to a global vector.
void scatter_add(const Term& t, const Vec4& v, Eigen::VectorXd& global);

}  // namespace phigamma
