// The split of the shear modulus along a compression into its family and rearrangement parts
// (seed paper Sec. III C): G_r(P) is the sum of the jumps Delta G of G at the network changes met
// between the start of the path and P, G_f = G - G_r (so G_f -> G0 of the first family as P -> P0).
#pragma once

#include <vector>

#include "continuation/records.hpp"

namespace phigamma {

struct ModulusSplit {
  std::vector<double> P, G, G_f, G_r;  ///< at every sample with a finite G, in path order
  std::vector<int> family;             ///< index into PathResult::families of each sample
  /// Per family: Delta G of the change that began it (0 for the first family and after an
  /// unjammed gap), as added to G_r there.
  std::vector<double> jump;
};

/// Delta G of the event that began family f (see split_modulus); NaN if f has no start event.
/// Normally EventRecord::dG (G after minus G before, both by linear response at the event states).
/// At a fold (an instability event) G before diverges, as lambda_min -> 0 there; the jump is then
/// taken from the last sample of the old family before its fold state (its end sample), as the
/// paper's finite steps measure it, to the first sample of the new family.
double change_in_G(const PathResult& path, int f);

/// From the samples (SampleDetail::moduli or more) and events of a path.
ModulusSplit split_modulus(const PathResult& path);

}  // namespace phigamma
