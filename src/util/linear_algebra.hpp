// The choice between dense and sparse linear algebra for Hessian solves and eigenvalues.
#pragma once

namespace phigamma {

/// `automatic` is dense up to kDenseDofLimit free degrees of freedom and sparse above (always
/// dense where the sparse path cannot know the zero modes: collective floppy modes,
/// FloppyParticles::extra_zero_modes > 0). Both give the same numbers to round-off (tests).
enum class LinearAlgebra { automatic, dense, sparse };
inline constexpr int kDenseDofLimit = 400;
inline bool use_sparse(LinearAlgebra choice, int n_free, int extra_zero_modes = 0) {
  if (choice == LinearAlgebra::dense || extra_zero_modes > 0) return false;
  return choice == LinearAlgebra::sparse || n_free > kDenseDofLimit;
}

}  // namespace phigamma
