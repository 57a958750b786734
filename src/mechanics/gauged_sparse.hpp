// Sparse linear algebra on the non-trivial space of a stiffness matrix, for large N: the known
// zero modes (translations, sliders) are removed by pinning one particle and a local penalty
// instead of the dense projectors and eigendecompositions of the small-N path.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "util/linear_algebra.hpp"
#include "mechanics/rattlers.hpp"
#include "model/packing.hpp"

namespace phigamma {

/// The two translations on a list of free dofs (indices into q): n x 2, orthonormal.
Eigen::MatrixXd translation_modes(const Packing& p, const std::vector<int>& dofs);

/// The known zero modes of the Hessian on a list of free dofs (positions into that list).
struct GaugeModes {
  int pinned_x = -1, pinned_y = -1;  ///< x and y of one non-slider particle, held at zero
  /// One per slider: the positions of its x and y and its unit axis (cos theta, sin theta).
  struct Axial {
    int x, y;
    double c, s;
  };
  std::vector<Axial> axial;
  Eigen::MatrixXd basis;  ///< orthonormal basis of all zero modes (n x (2 + sliders))
};
/// The zero modes on `dofs` (= non_rattler_dofs(p, f)): the two translations and the sliders' axial
/// translations. Throws std::logic_error if every particle is a slider.
GaugeModes gauge_modes(const Packing& p, const std::vector<int>& dofs, const FloppyParticles& f);

/// M restricted to the free dofs: rows and columns `dofs` of a sparse matrix.
Eigen::SparseMatrix<double> restrict_to(const Eigen::SparseMatrix<double>& M, const std::vector<int>& dofs);

/// A symmetric sparse matrix M (n x n), optionally bordered by one row and column (b, k)
///   K = [[M, b], [b^T, k]],
/// acting on the complement of its zero modes [Z; 0] (Z = GaugeModes::basis, exact null vectors of
/// M up to the slider test; they are refined here). Factorised once by a sparse LDL^T of M with
/// one particle pinned and c e e^T added for each axial vector e, corrected by the Woodbury formula
/// to c v v^T for the refined zero modes v; the border enters through its Schur complement
/// k - b^T M^+ b (b is projected onto the complement). On the complement of Z this penalised, pinned matrix has the inertia of M (the
/// penalty vanishes there; pinning removes the translations without changing the inertia because
/// they are the radical of the form), so its pivots give the number of negative eigenvalues.
class GaugedSparseMatrix {
 public:
  GaugedSparseMatrix(const Eigen::SparseMatrix<double>& M, const GaugeModes& z,
                     const Eigen::VectorXd& b = {}, double k = 0);
  ~GaugedSparseMatrix();
  GaugedSparseMatrix(GaugedSparseMatrix&&) noexcept;
  GaugedSparseMatrix& operator=(GaugedSparseMatrix&&) noexcept;

  /// False if the factorisation broke down (a zero pivot: M singular beyond its known modes).
  bool ok() const { return m_ok; }
  int size() const { return m_n + (m_bordered ? 1 : 0); }
  /// The zero modes used (n x k, orthonormal): the translations, then the sliders' axial modes
  /// refined to exact eigenvectors of M (GaugeModes::basis holds the bare axial vectors).
  const Eigen::MatrixXd& zero_modes() const { return m_Z; }
  /// x = K^+ r on the complement: r is projected onto it first, and so is x. One column per rhs.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& r) const;
  /// Number of negative eigenvalues of K on the complement (the inertia of the factorisation).
  int negative_eigenvalues() const;
  /// The smallest eigenvalue of K on the complement when it is stable (no negative eigenvalue);
  /// otherwise the negative eigenvalue nearest zero (the most negative one whenever only one
  /// eigenvalue is negative, as next to the folds that end families). Shift-invert Lanczos with
  /// full reorthogonalisation; -inf if the factorisation failed.
  double min_eigenvalue() const;

 private:
  struct Factor;
  void project(Eigen::Ref<Eigen::MatrixXd> x) const;  ///< onto the complement of [Z; 0]
  Eigen::MatrixXd solve_m(const Eigen::MatrixXd& r) const;  ///< M^+ r for r in the complement
  int m_n = 0;
  bool m_bordered = false;
  bool m_ok = false;
  Eigen::MatrixXd m_Z;
  std::vector<int> m_reduced;  ///< position in the pinned system of each dof, -1 if pinned
  std::unique_ptr<Factor> m_factor;
  Eigen::VectorXd m_b, m_Sb;   ///< border and M^+ b
  double m_schur = 0;          ///< k - b^T M^+ b
  mutable double m_min_eigenvalue = 0;
  mutable bool m_have_min = false;
};

/// The zero modes of a sparse symmetric positive semi-definite M (n x n, the Hessian on the free
/// dofs) beyond the two translations of `z` (its axial modes are ignored): an orthonormal basis,
/// orthogonal to the translations, of the eigenvectors with eigenvalue below `tau`. Block
/// shift-invert subspace iteration on M with one particle pinned, shifted by tau / 10.
Eigen::MatrixXd null_space_beyond_translations(const Eigen::SparseMatrix<double>& M,
                                               const GaugeModes& z, double tau);

}  // namespace phigamma
