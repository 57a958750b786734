// Validity of a packing: do any two particle cores (segments) cross? (MODEL.md section 5)
#pragma once

#include "model/packing.hpp"

namespace phigamma {

/// Number of pair images whose segments intersect, decided with CGAL's exact predicates. Crossed
/// cores are a spurious local minimum of the endpoint-sum model: such a packing is invalid.
/// Always 0 for disks.
int crossed_segment_pairs(const Packing& p);
inline bool has_crossed_segments(const Packing& p) { return crossed_segment_pairs(p) > 0; }

}  // namespace phigamma
