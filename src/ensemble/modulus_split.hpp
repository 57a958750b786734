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
};

/// From the samples (SampleDetail::moduli or more) and events of a path; Delta G of an event is
/// EventRecord::dG (G after minus G before, both from linear response at the event states).
ModulusSplit split_modulus(const PathResult& path);

}  // namespace phigamma
