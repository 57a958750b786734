// Rattlers (unconstrained particles) and sliders (one free axial translation), MODEL.md section 9.
#pragma once

#include <vector>

#include "util/linear_algebra.hpp"
#include "model/packing.hpp"
#include "model/terms.hpp"

namespace phigamma {

struct FloppyParticles {
  std::vector<char> rattler;  ///< per particle
  std::vector<char> slider;   ///< per particle (never set for rattlers or disks)
  int n_rattlers = 0;
  int n_sliders = 0;
  /// Zero modes of H on the non-rattler space beyond the two translations and the sliders that
  /// are not localised on one particle (collective floppy motions); normally 0.
  int extra_zero_modes = 0;
};

struct RattlerOptions {
  /// Eigenvalues below zero_threshold * lambda_max are zero modes. Exact zero modes sit at
  /// ~1e-16 lambda_max; quartic modes (eigenvalues ~P times a prefactor that can be small) must
  /// stay above it down to P ~ 1e-7, hence 1e-12.
  double zero_threshold = 1e-12;
  bool use_null_space = true;  ///< the Hessian null-space check
  /// Dense eigendecomposition (O(n^3)) or sparse shift-invert subspace iteration for the null space.
  LinearAlgebra linear_algebra = LinearAlgebra::automatic;
};

/// Operational definition (documented in README.md): iteratively remove disks with fewer than 3
/// contacts and circulo-lines with fewer than 2 (contacts with removed particles do not count),
/// then use the zero modes of H (translations lifted) to catch particles all of whose degrees of
/// freedom are free (rattlers, removed and the count rule re-applied) and circulo-lines whose
/// axial translation is a zero mode (sliders). `active` are the active terms with Hessians.
FloppyParticles find_floppy_particles(const Packing& p, const std::vector<Term>& active,
                                      const RattlerOptions& opt = {});

/// The terms between non-rattlers: the load-bearing network. A rattler resting against a neighbour
/// (overlap at round-off level) would otherwise add spurious stiffness V'' to H and Xi.
std::vector<Term> backbone_terms(const std::vector<Term>& terms, const FloppyParticles& f);

/// Degrees of freedom of the non-rattler particles (indices into q), in order.
std::vector<int> non_rattler_dofs(const Packing& p, const FloppyParticles& f);

/// Contacts per particle, for the count rule (a merged end-end contact counts once for each).
std::vector<int> contacts_per_particle(const Packing& p, const std::vector<Term>& active,
                                       const std::vector<char>& excluded);

}  // namespace phigamma
