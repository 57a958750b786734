// Contact networks: the set of active terms with their projection states, contact types, counts and
// a canonical signature (MODEL.md sections 3 and 9-10).
#pragma once

#include <string>
#include <vector>

#include "model/packing.hpp"
#include "model/terms.hpp"

namespace phigamma {

/// A contact network: the sorted set of active terms, each with its interior / clamped state.
/// Two states are in the same geometrical family only if their networks are equal.
struct Network {
  std::vector<TermState> terms;  ///< sorted, unique
  friend bool operator==(const Network&, const Network&) = default;
};

/// The network of a list of active terms (as evaluated, automatic projection).
Network network_of(const std::vector<Term>& active);

/// Express the image shifts in the gauge where every centre of p is wrapped into the primary cell:
/// the gauge for comparing two networks term by term (diff()) at one state or at nearby states.
Network primary_cell_network(const Network& net, const Packing& p);

/// Express the image shifts of a network in a canonical gauge: the shifts along a breadth-first
/// spanning tree of the contacts vanish (ties broken in the gauge where every centre of p is in
/// the primary cell). Networks of wrapped and unwrapped copies of a state, and of states of one
/// family whose particles have crossed cell edges, then compare equal.
Network canonical_network(const Network& net, const Packing& p);

/// Canonical text form: terms sorted, "A>B:a:m" (focus a of B on the middle of A) or "A>B:a:e+/-"
/// (clamped at end +/- of A), "i-j" for disks, each with "@m1,m2" the image shift; joined by ";".
std::string signature(const Network& canonical);

/// Contact types (MODEL.md section 3, FORMATS.md eval "contacts"). A contact is one term, except
/// that the two coincident clamped terms of an end-end contact are merged into one. end_end and
/// end_middle count contacts of those types *outside* middle-middle pairs; a middle-middle pair
/// (two end-middle terms in opposite directions in one pair image) is counted once in
/// middle_middle. total = end_end + end_middle + middle_middle contacts in the paper's sense;
/// constraints = end_end + end_middle + 2 middle_middle is the N_c of isostatic counting.
struct ContactCounts {
  int total = 0;
  int end_end = 0;
  int end_middle = 0;
  int middle_middle = 0;
  int constraints = 0;
};

/// One contact for counting: the particles it joins and the terms it is made of.
struct Contact {
  int i = 0, j = 0;  ///< particles (A and B of the first term)
  bool end_end = false;
  std::vector<TermState> terms;  ///< 1, or 2 for a merged end-end contact
};

std::vector<Contact> contacts_of(const Network& net, Shape shape);
ContactCounts count_contacts(const Network& net, Shape shape);

/// Differences between two networks in the same gauge.
struct NetworkDiff {
  std::vector<TermState> added, removed;  ///< terms present in only one of them
  std::vector<TermState> retyped;         ///< same key, other projection state (state after)
  bool empty() const { return added.empty() && removed.empty() && retyped.empty(); }
};
/// Terms of `after` not in `before` and vice versa; compare networks in one gauge
/// (primary_cell_network of the same or nearby states), not canonical_network(), whose tree
/// gauge changes with the network.
NetworkDiff diff(const Network& before, const Network& after);

}  // namespace phigamma
