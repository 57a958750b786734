// Assembly of energy, gradient and Hessian from terms.
#include "model/energy.hpp"

#include <cmath>
#include <limits>

namespace phigamma {

int scatter_entries(const Term& t, std::array<ScatterEntry, 6>& e) {
  int n = 0;
  e[n++] = {0, t.dof_A[0], -1.0};
  e[n++] = {0, t.dof_B[0], 1.0};
  e[n++] = {1, t.dof_A[1], -1.0};
  e[n++] = {1, t.dof_B[1], 1.0};
  if (t.dof_A[2] >= 0) e[n++] = {2, t.dof_A[2], 1.0};
  if (t.dof_B[2] >= 0) e[n++] = {3, t.dof_B[2], 1.0};
  return n;
}

void scatter_add(const Term& t, const Vec4& v, Eigen::VectorXd& global) {
  std::array<ScatterEntry, 6> e;
  const int n = scatter_entries(t, e);
  for (int k = 0; k < n; ++k) global[e[k].dof] += e[k].coeff * v[e[k].zeta];
}

double energy(const std::vector<Term>& terms) {
  double u = 0;
  for (const Term& t : terms) u += t.V;
  return u;
}

double energy_roundoff(const std::vector<Term>& terms, double L) {
  double e = 0;
  for (const Term& t : terms) e += std::abs(t.dV) * L + t.V;
  return std::numeric_limits<double>::epsilon() * e;
}

double gradient_roundoff(const std::vector<Term>& terms, double L) {
  double s = 0;
  for (const Term& t : terms) s += (t.d2V * t.d2V) * t.g.grad.squaredNorm();
  return std::numeric_limits<double>::epsilon() * L * std::sqrt(s);
}

Eigen::VectorXd gradient(const std::vector<Term>& terms, int n_dof) {
  Eigen::VectorXd g;
  gradient(terms, n_dof, g);
  return g;
}

void gradient(const std::vector<Term>& terms, int n_dof, Eigen::VectorXd& g) {
  g.setZero(n_dof);
  for (const Term& t : terms) scatter_add(t, t.dV * t.g.grad, g);
}

namespace {

Mat4 local_hessian(const Term& t, HessianPart part) {
  switch (part) {
    case HessianPart::stiffness:
      return t.d2V * t.g.grad * t.g.grad.transpose();
    case HessianPart::stress:
      return t.dV * t.g.hess;
    case HessianPart::full:
    default:
      return t.d2V * t.g.grad * t.g.grad.transpose() + t.dV * t.g.hess;
  }
}

template <class Add>
void assemble(const std::vector<Term>& terms, HessianPart part, Add&& add) {
  std::array<ScatterEntry, 6> e;
  for (const Term& t : terms) {
    const Mat4 h = local_hessian(t, part);
    const int n = scatter_entries(t, e);
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) {
        add(e[a].dof, e[b].dof, e[a].coeff * e[b].coeff * h(e[a].zeta, e[b].zeta));
      }
    }
  }
}

}  // namespace

Eigen::MatrixXd hessian_dense(const std::vector<Term>& terms, int n_dof, HessianPart part) {
  Eigen::MatrixXd H;
  hessian_dense(terms, n_dof, part, H);
  return H;
}

void hessian_dense(const std::vector<Term>& terms, int n_dof, HessianPart part, Eigen::MatrixXd& H) {
  H.setZero(n_dof, n_dof);
  assemble(terms, part, [&](int i, int j, double v) { H(i, j) += v; });
  // Accumulation order differs between (i,j) and (j,i) where a term touches one particle twice
  // (self images); averaging makes H exactly symmetric.
  for (int i = 0; i < n_dof; ++i) {
    for (int j = i + 1; j < n_dof; ++j) H(i, j) = H(j, i) = 0.5 * (H(i, j) + H(j, i));
  }
}

Eigen::SparseMatrix<double> hessian_sparse(const std::vector<Term>& terms, int n_dof,
                                           HessianPart part) {
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(terms.size() * 36);
  assemble(terms, part, [&](int i, int j, double v) { trip.emplace_back(i, j, v); });
  Eigen::SparseMatrix<double> H(n_dof, n_dof);
  H.setFromTriplets(trip.begin(), trip.end());
  const Eigen::SparseMatrix<double> Ht = H.transpose();
  return 0.5 * (H + Ht);
}

}  // namespace phigamma
