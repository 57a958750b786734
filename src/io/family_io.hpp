// Families and events of the continuation engine in HDF5 (FORMATS.md, "Family file").
#pragma once

#include <string>
#include <vector>

#include <H5Cpp.h>

#include "continuation/records.hpp"
#include "io/provenance.hpp"

namespace phigamma {

/// Write `families` under root/families/<id>/ and `events` under root/events/ in the layout of
/// FORMATS.md. Family ids and the start_event / end_event / family_before / family_after indices
/// are written as stored, so callers that merge several paths renumber them first.
/// Beyond the contract: per-sample `dphi_dgamma_P`, `curvature`, `min_eigenvalue`, `contacts`,
/// `rattlers`; family attributes `G0`, `eta`, `G0_err`, `eta_err`, `G0_nonaffine`,
/// `eta_nonaffine`, the gamma / phi / P ranges and the packing at the family's start
/// (`start_state`); event datasets `gamma_after`, `phi_after`, `P_after`, `tau`,
/// `family_before`, `family_after`, `n_added`, `n_removed`, `n_retyped`.
void write_families_and_events(const H5::Group& root, const std::vector<FamilyRecord>& families,
                               const std::vector<EventRecord>& events);

/// A complete family file (provenance on the root, written atomically), plus the root
/// attributes `completed` (int64 0/1), `message`, `steps`, `rejected_steps`.
void write_family_file(const std::string& path, const PathResult& result, const Provenance& prov);

}  // namespace phigamma
