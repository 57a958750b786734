// Test functions of a family along a path: each is >= 0 while the family is valid, and an event
// is a zero crossing (MODEL.md section 10; issue 4).
#pragma once

#include <string>
#include <vector>

#include "continuation/frozen_network.hpp"
#include "model/terms.hpp"

namespace phigamma {

enum class EventKind { contact_open, contact_close, type_change, instability };
std::string to_string(EventKind k);  ///< FORMATS.md names

/// One test function: its kind, the term it watches (not for instability), value and rate.
///  contact_open:  sigma_AB - r of a network term (frozen projection);
///  type_change:   l_A - |s*| for an interior network term, end * s* - l_A for a clamped one;
///  contact_close: r - sigma_AB of a term not in the network (automatic projection), between
///                 two non-rattlers;
///  instability:   smallest non-trivial eigenvalue of the stability matrix.
struct TestFunction {
  EventKind kind;
  TermKey key;
  double value = 0;
  double rate = 0;        ///< d value / d tau along the tangent (NaN if not available)
  bool has_rate = false;
};

/// All test functions at the state p of a family, with rates from the tangent t.
std::vector<TestFunction> test_functions(const Packing& p, const FrozenNetwork& fam, const FrozenEvaluation& e,
                                         const Tangent& t);

/// Value of the test function matching `f` (same kind and key) at another state, +inf if that
/// term cannot touch there.
double matching_value(const TestFunction& f, const std::vector<TestFunction>& at);

/// Rate of a term's distance r and projection s* along a tangent (affine rates and non-affine v).
struct TermRates {
  double r = 0;
  double s_star = 0;
};
TermRates term_rates(const Term& t, const Tangent& tan);

}  // namespace phigamma
