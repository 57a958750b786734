// Eigenvalues of large sparse symmetric matrices by Lanczos and shift-invert: the tools that
// replace dense eigendecompositions at large N (no physics here).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>

namespace phigamma {

/// A fixed, non-degenerate start vector (reproducible bit for bit); `column` gives others.
Eigen::VectorXd start_vector(int n, int column = 0);
/// An orthonormal basis of the columns of A (thin Householder QR; A of full column rank).
Eigen::MatrixXd orthonormal_columns(const Eigen::MatrixXd& A);

struct RitzPair {
  double theta = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd y;
};

/// Lanczos with full reorthogonalisation on a symmetric operator `op` (vector -> vector) that keeps
/// vectors in the subspace `proj` projects onto (of dimension `dimension`): the Ritz pair at the
/// largest (or smallest) end, converged to a residual 1e-11 |theta| or to the invariant subspace
/// found. C. Lanczos, J. Res. Natl. Bur. Stand. 45, 255 (1950).
template <class Op, class Proj>
RitzPair lanczos_extreme(int n, const Op& op, const Proj& proj, bool largest, int dimension) {
  constexpr double tol = 1e-11;
  RitzPair out;
  Eigen::VectorXd v = start_vector(n);
  proj(v);
  if (!(v.norm() > 0) || dimension <= 0) return out;
  const int max_iter = std::min(dimension, 200);
  Eigen::MatrixXd V(n, max_iter);
  std::vector<double> alpha, beta;
  V.col(0) = v / v.norm();
  for (int j = 0; j < max_iter; ++j) {
    Eigen::VectorXd w = op(Eigen::VectorXd(V.col(j)));
    proj(w);
    alpha.push_back(V.col(j).dot(w));
    for (int pass = 0; pass < 2; ++pass) w -= V.leftCols(j + 1) * (V.leftCols(j + 1).transpose() * w);
    const double b = w.norm();
    const int m = j + 1;
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(m, m);
    for (int i = 0; i < m; ++i) {
      T(i, i) = alpha[i];
      if (i + 1 < m) T(i, i + 1) = T(i + 1, i) = beta[i];
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(T);
    const int k = largest ? m - 1 : 0;
    const double theta = es.eigenvalues()[k];
    const double residual = std::abs(b * es.eigenvectors()(m - 1, k));
    const double scale = std::max(std::abs(es.eigenvalues()[0]), std::abs(es.eigenvalues()[m - 1]));
    if (residual <= tol * std::abs(theta) || b <= 1e-14 * scale || m == max_iter) {
      out.theta = theta;
      out.y = V.leftCols(m) * es.eigenvectors().col(k);
      return out;
    }
    beta.push_back(b);
    V.col(j + 1) = w / b;
  }
  return out;
}

/// A direction of negative curvature of a sparse symmetric M whose zero modes are unknown (the
/// full Hessian of a packing with its rattlers, next to a saddle): the eigenpair of the negative
/// eigenvalue nearest zero, by shift-invert Lanczos on M + shift I (shift > 0 keeps zero modes
/// regular). `negative` = 0 (and no vector) if M + shift I has no negative eigenvalue.
struct NegativeCurvature {
  int negative = 0;
  double value = 0;
  Eigen::VectorXd vector;
};
NegativeCurvature negative_curvature(const Eigen::SparseMatrix<double>& M, double shift);

/// max |M_ii| (at least 1e-300): the scale of shifts and penalties.
double max_abs_diagonal(const Eigen::SparseMatrix<double>& M);

/// The largest |eigenvalue| of a symmetric sparse M to ~1e-6 (power iteration from a fixed start
/// vector): the scale of relative eigenvalue thresholds.
double largest_eigenvalue_magnitude(const Eigen::SparseMatrix<double>& M);

}  // namespace phigamma
