// Lanczos-based eigenvalues of sparse symmetric matrices.
#include "util/sparse_eigen.hpp"

#include <Eigen/QR>
#include <Eigen/SparseCholesky>

namespace phigamma {

/// A fixed, non-degenerate start vector (reproducible bit for bit).
Eigen::VectorXd start_vector(int n, int column) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = std::sin(1.0 + 2.3 * i + 0.77 * column * (i + 1)) + 0.05;
  return v;
}

Eigen::MatrixXd orthonormal_columns(const Eigen::MatrixXd& A) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  return qr.householderQ() * Eigen::MatrixXd::Identity(A.rows(), A.cols());
}

NegativeCurvature negative_curvature(const Eigen::SparseMatrix<double>& M, double shift) {
  NegativeCurvature out;
  const int n = static_cast<int>(M.rows());
  if (n == 0) return out;
  Eigen::SparseMatrix<double> A = M;
  for (int i = 0; i < n; ++i) A.coeffRef(i, i) += shift;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  if (ldlt.info() != Eigen::Success) return out;
  out.negative = static_cast<int>((ldlt.vectorD().array() < 0).count());
  if (out.negative == 0) return out;
  auto op = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd { return ldlt.solve(v); };
  auto proj = [](Eigen::VectorXd&) {};
  const RitzPair r = lanczos_extreme(n, op, proj, false, n);
  if (!(r.theta < 0)) {
    out.negative = 0;
    return out;
  }
  out.value = 1.0 / r.theta - shift;
  out.vector = r.y.normalized();
  return out;
}

double max_abs_diagonal(const Eigen::SparseMatrix<double>& M) {
  double d = 0;
  for (int k = 0; k < M.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(M, k); it; ++it)
      if (it.row() == it.col()) d = std::max(d, std::abs(it.value()));
  return std::max(d, 1e-300);
}

double largest_eigenvalue_magnitude(const Eigen::SparseMatrix<double>& M) {
  const int n = static_cast<int>(M.rows());
  if (n == 0) return 0;
  Eigen::VectorXd x = start_vector(n).normalized();
  double lam = 0;
  for (int it = 0; it < 300; ++it) {
    const Eigen::VectorXd y = M * x;
    const double ny = y.norm();
    if (!(ny > 0)) return 0;
    if (std::abs(ny - lam) <= 1e-6 * ny && it > 5) return ny;
    lam = ny;
    x = y / ny;
  }
  return lam;
}

}  // namespace phigamma
