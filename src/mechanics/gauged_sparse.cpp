// Sparse stiffness solves and eigenvalues on the complement of the known zero modes.
#include "mechanics/gauged_sparse.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SparseCholesky>

#include "util/sparse_eigen.hpp"

namespace phigamma {

using SpMat = Eigen::SparseMatrix<double>;

namespace {

/// The positions of the pinned system: every dof but the two pinned ones.
struct Reduction {
  std::vector<int> reduced;  // position in the reduced system, -1 if pinned
  int n_reduced = 0;
};
Reduction reduction(int n, int pin_x, int pin_y) {
  Reduction r;
  r.reduced.assign(n, -1);
  for (int a = 0; a < n; ++a)
    if (a != pin_x && a != pin_y) r.reduced[a] = r.n_reduced++;
  return r;
}

/// The pinned matrix M[r, r] + penalty sum e e^T (axial vectors) + shift I.
SpMat reduced_matrix(const SpMat& M, const Reduction& red, const std::vector<GaugeModes::Axial>& axial,
                     double penalty, double shift) {
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(M.nonZeros() + 4 * axial.size() + red.n_reduced);
  for (int k = 0; k < M.outerSize(); ++k)
    for (SpMat::InnerIterator it(M, k); it; ++it) {
      const int i = red.reduced[it.row()], j = red.reduced[it.col()];
      if (i >= 0 && j >= 0) trip.emplace_back(i, j, it.value());
    }
  for (const GaugeModes::Axial& e : axial) {
    const int ix = red.reduced[e.x], iy = red.reduced[e.y];
    trip.emplace_back(ix, ix, penalty * e.c * e.c);
    trip.emplace_back(ix, iy, penalty * e.c * e.s);
    trip.emplace_back(iy, ix, penalty * e.s * e.c);
    trip.emplace_back(iy, iy, penalty * e.s * e.s);
  }
  if (shift != 0)
    for (int i = 0; i < red.n_reduced; ++i) trip.emplace_back(i, i, shift);
  SpMat A(red.n_reduced, red.n_reduced);
  A.setFromTriplets(trip.begin(), trip.end());
  return A;
}

}  // namespace

Eigen::MatrixXd translation_modes(const Packing& p, const std::vector<int>& dofs) {
  const int n = static_cast<int>(dofs.size());
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, 2);
  for (int a = 0; a < n; ++a) {
    const int c = dofs[a] % p.dof_per_particle();
    if (c < 2) T(a, c) = 1.0;
  }
  if (n > 0) {
    T.col(0).normalize();
    T.col(1).normalize();
  }
  return T;
}

GaugeModes gauge_modes(const Packing& p, const std::vector<int>& dofs, const FloppyParticles& f) {
  GaugeModes z;
  const int n = static_cast<int>(dofs.size());
  const int dpp = p.dof_per_particle();
  Eigen::MatrixXd B = translation_modes(p, dofs);
  for (int a = 0; a < n; ++a) {
    if (dofs[a] % dpp != 0) continue;
    const int i = dofs[a] / dpp;
    if (!f.slider.empty() && f.slider[i]) {
      z.axial.push_back({a, a + 1, std::cos(p.theta(i)), std::sin(p.theta(i))});
    } else if (z.pinned_x < 0) {
      z.pinned_x = a;
      z.pinned_y = a + 1;
    }
  }
  if (n > 0 && z.pinned_x < 0) throw std::logic_error("gauge_modes: every particle is a slider");
  B.conservativeResize(n, 2 + static_cast<int>(z.axial.size()));
  for (size_t s = 0; s < z.axial.size(); ++s) {
    B.col(2 + s).setZero();
    B(z.axial[s].x, 2 + s) = z.axial[s].c;
    B(z.axial[s].y, 2 + s) = z.axial[s].s;
  }
  z.basis = n > 0 ? orthonormal_columns(B) : B;
  return z;
}

SpMat restrict_to(const SpMat& M, const std::vector<int>& dofs) {
  std::vector<int> pos(M.rows(), -1);
  for (size_t a = 0; a < dofs.size(); ++a) pos[dofs[a]] = static_cast<int>(a);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(M.nonZeros());
  for (int k = 0; k < M.outerSize(); ++k)
    for (SpMat::InnerIterator it(M, k); it; ++it) {
      const int i = pos[it.row()], j = pos[it.col()];
      if (i >= 0 && j >= 0) trip.emplace_back(i, j, it.value());
    }
  const int n = static_cast<int>(dofs.size());
  SpMat R(n, n);
  R.setFromTriplets(trip.begin(), trip.end());
  return R;
}

struct GaugedSparseMatrix::Factor {
  Eigen::SimplicialLDLT<SpMat> ldlt;  // B = pinned M + c E E^T (E: the axial vectors)
  // Woodbury correction to A = pinned M + c V V^T (V: the true zero modes beyond the
  // translations): A = B + U C U^T with U = [V, E] and C = diag(c, -c).
  Eigen::MatrixXd U, W;                // W = B^-1 U
  Eigen::LDLT<Eigen::MatrixXd> S;      // C^-1 + U^T B^-1 U
  int negative_correction = 0;         // neg(A) - neg(B) = pos(S) - k
  SpMat pinned;                        // pinned M, for the residual of A
  double c = 0;
  Eigen::MatrixXd woodbury(const Eigen::MatrixXd& r) const {
    Eigen::MatrixXd y = ldlt.solve(r);
    return y - W * S.solve(U.transpose() * y);
  }
  Eigen::MatrixXd solve(const Eigen::MatrixXd& r) const {
    if (U.cols() == 0) return ldlt.solve(r);
    // Next to a fold B is nearly singular and the Woodbury formula loses digits as cond(B)^2:
    // two steps of iterative refinement on A itself bring the error back to ~cond(A) eps.
    const int ns = static_cast<int>(U.cols() / 2);
    Eigen::MatrixXd y = woodbury(r);
    for (int step = 0; step < 2; ++step) {
      const Eigen::MatrixXd Ay = pinned * y + c * U.leftCols(ns) * (U.leftCols(ns).transpose() * y);
      y += woodbury(r - Ay);
    }
    return y;
  }
};

namespace {

/// The k zero modes of M beyond the translations nearest zero, as exact eigenvectors: the axial
/// vectors are zero modes only to the accuracy of the slider test (|M e| ~ 1e-8 |M| at P = 1e-7),
/// and a penalty or projection along them would carry that error into every solve. Block
/// shift-invert subspace iteration on the pinned M (A = reduced_matrix(M, red, {}, 0, 0)), started
/// from the axial vectors.
Eigen::MatrixXd refined_zero_modes(const SpMat& M, const SpMat& A, const Reduction& red, const GaugeModes& z,
                                   double scale) {
  const int n = static_cast<int>(M.rows()), nr = red.n_reduced, k = static_cast<int>(z.axial.size());
  Eigen::SimplicialLDLT<SpMat> F(reduced_matrix(M, red, {}, 0.0, 1e-10 * scale));
  const int block = std::min(nr, k + 4);
  Eigen::MatrixXd X(nr, block);
  for (int c = 0; c < block; ++c) X.col(c) = start_vector(nr, c);
  for (int s = 0; s < k; ++s) {
    X.col(s).setZero();
    X(red.reduced[z.axial[s].x], s) = z.axial[s].c;
    X(red.reduced[z.axial[s].y], s) = z.axial[s].s;
  }
  X = orthonormal_columns(X);
  Eigen::VectorXd previous = Eigen::VectorXd::Constant(k, std::numeric_limits<double>::infinity());
  for (int it = 0; it < 30; ++it) {
    X = orthonormal_columns(F.solve(X));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(X.transpose() * (A * X));
    // Order the Ritz pairs by |theta|: the k smallest are the zero modes.
    std::vector<int> order(block);
    for (int c = 0; c < block; ++c) order[c] = c;
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return std::abs(es.eigenvalues()[a]) < std::abs(es.eigenvalues()[b]); });
    Eigen::MatrixXd Y(nr, block);
    Eigen::VectorXd theta(k);
    for (int c = 0; c < block; ++c) Y.col(c) = X * es.eigenvectors().col(order[c]);
    for (int c = 0; c < k; ++c) theta[c] = es.eigenvalues()[order[c]];
    X = Y;
    const double change = (theta - previous).cwiseAbs().maxCoeff();
    previous = theta;
    const Eigen::MatrixXd R = A * X.leftCols(k) - X.leftCols(k) * theta.asDiagonal();
    if (R.cwiseAbs().maxCoeff() <= 1e-14 * scale && change <= 1e-15 * scale) break;
  }
  Eigen::MatrixXd V = Eigen::MatrixXd::Zero(n, k);
  for (int a = 0; a < n; ++a)
    if (red.reduced[a] >= 0) V.row(a) = X.row(red.reduced[a]).head(k);
  const Eigen::MatrixXd T = z.basis.leftCols(2);
  V -= T * (T.transpose() * V);
  return orthonormal_columns(V);
}

}  // namespace

GaugedSparseMatrix::~GaugedSparseMatrix() = default;
GaugedSparseMatrix::GaugedSparseMatrix(GaugedSparseMatrix&&) noexcept = default;
GaugedSparseMatrix& GaugedSparseMatrix::operator=(GaugedSparseMatrix&&) noexcept = default;

GaugedSparseMatrix::GaugedSparseMatrix(const SpMat& M, const GaugeModes& z, const Eigen::VectorXd& b, double k)
    : m_n(static_cast<int>(M.rows())), m_bordered(b.size() > 0), m_Z(z.basis), m_factor(std::make_unique<Factor>()) {
  if (M.rows() != M.cols() || z.basis.rows() != M.rows() || (m_bordered && b.size() != M.rows()))
    throw std::logic_error("GaugedSparseMatrix: dimension mismatch");
  if (m_n == 0) return;
  const Reduction red = reduction(m_n, z.pinned_x, z.pinned_y);
  m_reduced = red.reduced;
  // The penalty c e e^T lifts each axial mode to ~ the diagonal of M: well conditioned.
  const double c = max_abs_diagonal(M);
  Factor& f = *m_factor;
  f.ldlt.compute(reduced_matrix(M, red, z.axial, c, 0.0));
  m_ok = f.ldlt.info() == Eigen::Success && f.ldlt.vectorD().allFinite() && (f.ldlt.vectorD().array() != 0).all();
  if (!m_ok) return;
  if (!z.axial.empty()) {
    const int ns = static_cast<int>(z.axial.size());
    f.pinned = reduced_matrix(M, red, {}, 0.0, 0.0);
    f.c = c;
    const Eigen::MatrixXd V = refined_zero_modes(M, f.pinned, red, z, c);
    m_Z.resize(m_n, 2 + ns);
    m_Z.leftCols(2) = z.basis.leftCols(2);
    m_Z.rightCols(ns) = V;
    f.U = Eigen::MatrixXd::Zero(red.n_reduced, 2 * ns);
    for (int a = 0; a < m_n; ++a)
      if (red.reduced[a] >= 0) f.U.row(red.reduced[a]).head(ns) = V.row(a);
    for (int s = 0; s < ns; ++s) {
      f.U(red.reduced[z.axial[s].x], ns + s) = z.axial[s].c;
      f.U(red.reduced[z.axial[s].y], ns + s) = z.axial[s].s;
    }
    f.W = f.ldlt.solve(f.U);
    Eigen::MatrixXd S = f.U.transpose() * f.W;
    S.diagonal().head(ns).array() += 1.0 / c;
    S.diagonal().tail(ns).array() -= 1.0 / c;
    f.S.compute(0.5 * (S + S.transpose()));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (S + S.transpose()), Eigen::EigenvaluesOnly);
    f.negative_correction = static_cast<int>((es.eigenvalues().array() > 0).count()) - ns;
    m_ok = es.eigenvalues().cwiseAbs().minCoeff() > 0;
  }
  if (m_ok && m_bordered) {
    m_b = b - m_Z * (m_Z.transpose() * b);
    m_Sb = solve_m(m_b);
    m_schur = k - m_b.dot(m_Sb);
    m_ok = std::isfinite(m_schur) && m_schur != 0;
  }
}

void GaugedSparseMatrix::project(Eigen::Ref<Eigen::MatrixXd> x) const {
  x.topRows(m_n) -= m_Z * (m_Z.transpose() * x.topRows(m_n));
}

Eigen::MatrixXd GaugedSparseMatrix::solve_m(const Eigen::MatrixXd& r) const {
  const int nr = static_cast<int>(m_factor->ldlt.rows());
  Eigen::MatrixXd rr(nr, r.cols());
  for (int a = 0; a < m_n; ++a)
    if (m_reduced[a] >= 0) rr.row(m_reduced[a]) = r.row(a);
  const Eigen::MatrixXd xr = m_factor->solve(rr);
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(m_n, r.cols());
  for (int a = 0; a < m_n; ++a)
    if (m_reduced[a] >= 0) x.row(a) = xr.row(m_reduced[a]);
  project(x);
  return x;
}

Eigen::MatrixXd GaugedSparseMatrix::solve(const Eigen::MatrixXd& r_in) const {
  if (r_in.rows() != size()) throw std::logic_error("GaugedSparseMatrix::solve: dimension mismatch");
  Eigen::MatrixXd r = r_in;
  if (m_n == 0) return Eigen::MatrixXd::Zero(r.rows(), r.cols());
  project(r);
  const Eigen::MatrixXd x = solve_m(r.topRows(m_n));
  if (!m_bordered) return x;
  // Block elimination: M x + b s = r_x, b^T x + k s = r_s.
  Eigen::MatrixXd out(m_n + 1, r.cols());
  for (int c = 0; c < r.cols(); ++c) {
    const double s = (r(m_n, c) - m_b.dot(x.col(c))) / m_schur;
    out.col(c).head(m_n) = x.col(c) - s * m_Sb;
    out(m_n, c) = s;
  }
  return out;
}

int GaugedSparseMatrix::negative_eigenvalues() const {
  if (m_n == 0) return 0;
  int neg = static_cast<int>((m_factor->ldlt.vectorD().array() < 0).count()) + m_factor->negative_correction;
  if (m_bordered && m_schur < 0) ++neg;
  return neg;
}

double GaugedSparseMatrix::min_eigenvalue() const {
  if (m_have_min) return m_min_eigenvalue;
  m_have_min = true;
  const int dim = size() - static_cast<int>(m_Z.cols());
  if (!m_ok || dim <= 0) return m_min_eigenvalue = -std::numeric_limits<double>::infinity();
  const bool stable = negative_eigenvalues() == 0;
  auto op = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd { return solve(v); };
  auto proj = [&](Eigen::VectorXd& v) { project(v); };
  // Shift-invert: the eigenvalue nearest zero is the extreme of K^+ (largest if stable, else
  // the most negative).
  const RitzPair r = lanczos_extreme(size(), op, proj, stable, dim);
  return m_min_eigenvalue = 1.0 / r.theta;
}

Eigen::MatrixXd null_space_beyond_translations(const SpMat& M, const GaugeModes& z, double tau) {
  const int n = static_cast<int>(M.rows());
  const Reduction red = reduction(n, z.pinned_x, z.pinned_y);
  const int nr = red.n_reduced;
  if (nr == 0) return Eigen::MatrixXd::Zero(n, 0);
  const double shift = 0.1 * tau;
  const SpMat A = reduced_matrix(M, red, {}, 0.0, 0.0);
  Eigen::SimplicialLDLT<SpMat> ldlt(reduced_matrix(M, red, {}, 0.0, shift));
  if (ldlt.info() != Eigen::Success) throw std::runtime_error("null_space_beyond_translations: factorisation failed");
  // Block shift-invert subspace iteration with Rayleigh-Ritz on A: the eigenvalues of A nearest
  // -shift converge by a factor ~shift / lambda per step. Grow the block until it holds a mode
  // that is not a zero mode, so that all zero modes are in it.
  Eigen::MatrixXd Znull;
  for (int block = std::min(nr, 8);; block = std::min(nr, 2 * block)) {
    Eigen::MatrixXd X(nr, block);
    for (int c = 0; c < block; ++c) X.col(c) = start_vector(nr, c);
    X = orthonormal_columns(X);
    std::vector<int> zero;
    int previous = -1;
    for (int it = 0; it < 60; ++it) {
      X = orthonormal_columns(ldlt.solve(X));
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(X.transpose() * (A * X));
      X = X * es.eigenvectors();
      const Eigen::MatrixXd R = A * X - X * es.eigenvalues().asDiagonal();
      zero.clear();
      bool settled = true;
      for (int c = 0; c < block; ++c) {
        if (std::abs(es.eigenvalues()[c]) > tau) continue;
        zero.push_back(c);
        settled = settled && R.col(c).norm() <= tau;
      }
      if (settled && static_cast<int>(zero.size()) == previous) break;
      previous = static_cast<int>(zero.size());
    }
    const int n_zero = static_cast<int>(zero.size());
    if (n_zero < block || block == nr) {
      Znull.resize(nr, n_zero);
      for (int c = 0; c < n_zero; ++c) Znull.col(c) = X.col(zero[c]);
      break;
    }
  }
  Eigen::MatrixXd Zfull = Eigen::MatrixXd::Zero(n, Znull.cols());
  for (int a = 0; a < n; ++a)
    if (red.reduced[a] >= 0) Zfull.row(a) = Znull.row(red.reduced[a]);
  if (Zfull.cols() == 0) return Zfull;
  const Eigen::MatrixXd T = z.basis.leftCols(2);
  Zfull -= T * (T.transpose() * Zfull);
  return orthonormal_columns(Zfull);
}

}  // namespace phigamma
