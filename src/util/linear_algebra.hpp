// The choice between dense and sparse linear algebra for Hessian solves and eigenvalues.
#pragma once

namespace phigamma {

/// `automatic` is dense up to kDenseDofLimit free degrees of freedom and sparse above (always
/// dense where the sparse path cannot know the zero modes: collective floppy modes,
/// FloppyParticles::extra_zero_modes > 0). Both give the same numbers to round-off (tests).
/// The sparse path is faster from ~50 dofs on (bench_sparse: 2x at N = 16, 10-30x at N = 64 for
/// R = 1.5); the limit keeps N <= 16 packings (the maps, most tests) on the dense reference.
enum class LinearAlgebra { automatic, dense, sparse };
inline constexpr int kDenseDofLimit = 100;
inline bool use_sparse(LinearAlgebra choice, int n_free, int extra_zero_modes = 0) {
  if (choice == LinearAlgebra::dense || extra_zero_modes > 0) return false;
  return choice == LinearAlgebra::sparse || n_free > kDenseDofLimit;
}

}  // namespace phigamma
