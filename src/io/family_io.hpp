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
/// `family_before`, `family_after`, `n_added`, `n_removed`, `n_retyped`, and `terms` (int64, one
/// row per changed term: event, list 0 added / 1 removed / 2 retyped, A, B, a, m1, m2, interior,
/// end).
/// `with_state` (if given, one flag per event) limits the before / after packings to the flagged
/// events (maps: the events of the jamming line), recorded in the int64 dataset `has_state`.
void write_families_and_events(const H5::Group& root, const std::vector<FamilyRecord>& families,
                               const std::vector<EventRecord>& events,
                               const std::vector<char>* with_state = nullptr);

/// Read back what write_families_and_events wrote (used to resume interrupted maps). The
/// networks of the families are not stored, only their signatures; the added / removed /
/// retyped terms of events come from `terms` (empty in files written before it existed).
/// Throws std::runtime_error on a malformed group.
void read_families_and_events(const H5::Group& root, std::vector<FamilyRecord>& families,
                              std::vector<EventRecord>& events);

/// A complete family file (provenance on the root, written atomically), plus the root
/// attributes `completed` (int64 0/1), `message`, `steps`, `rejected_steps`.
void write_family_file(const std::string& path, const PathResult& result, const Provenance& prov);

}  // namespace phigamma
