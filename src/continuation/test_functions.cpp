// Test functions of the continuation engine.
#include "continuation/test_functions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mechanics/network_margin.hpp"
#include "model/affine.hpp"
#include "model/neighbour_list.hpp"

namespace phigamma {

namespace {
constexpr double kCloseSkin = 0.25;  // [sigma_s]
}  // namespace

std::string to_string(EventKind k) {
  switch (k) {
    case EventKind::contact_open: return "contact_open";
    case EventKind::contact_close: return "contact_close";
    case EventKind::type_change: return "type_change";
    case EventKind::instability: return "instability";
  }
  return "?";
}

TermRates term_rates(const Term& t, const Tangent& tan) {
  Vec4 z = local_velocity(t, tan.v, -1);
  if (tan.dgamma != 0) z += tan.dgamma * zeta_velocity(t, field_shear);
  if (tan.dlnlambda != 0) z += tan.dlnlambda * zeta_velocity(t, field_scaling);
  return {t.g.grad.dot(z), projection_gradient(t).dot(z)};
}

std::vector<TestFunction> test_functions(const Packing& p, const FrozenNetwork& fam, const FrozenEvaluation& e,
                                         const Tangent& tan) {
  std::vector<TestFunction> out;
  out.reserve(2 * e.terms.size() + 1);
  // The network's keys, sorted (a set of them cost an allocation per term at every step).
  std::vector<TermKey> in_network;
  in_network.reserve(e.terms.size());
  for (const Term& t : e.terms) {
    in_network.push_back(t.key);
    const TermRates r = term_rates(t, tan);
    out.push_back({EventKind::contact_open, t.key, t.sigma - t.g.r, -r.r, true});
    const double lA = p.half_length[t.key.A];
    if (lA > 0) {
      if (t.g.interior) {
        const double sgn = t.g.s_star >= 0 ? 1.0 : -1.0;
        out.push_back({EventKind::type_change, t.key, lA - std::abs(t.g.s_star), -sgn * r.s_star, true});
      } else {
        out.push_back({EventKind::type_change, t.key, t.g.end * t.g.s_star - lA, t.g.end * r.s_star, true});
      }
    }
  }
  // Closing contacts: pairs within a skin of touching, so that a pair that comes into contact
  // during a step is already watched at its start (a step moves particles by far less than
  // the skin: max_step 1e-2 in gamma or phi moves them by ~1e-2 L).
  std::sort(in_network.begin(), in_network.end());
  const auto& rattler = fam.floppy().rattler;
  for (const Term& t : candidate_terms(p, find_pair_images(p, kCloseSkin, PairSearch::automatic), false, kCloseSkin)) {
    if (std::binary_search(in_network.begin(), in_network.end(), t.key) || rattler[t.key.A] || rattler[t.key.B]) continue;
    out.push_back({EventKind::contact_close, t.key, t.g.r - t.sigma, term_rates(t, tan).r, true});
  }
  // The tangent's solve has the smallest non-trivial eigenvalue of the same stability matrix.
  TestFunction inst{EventKind::instability, TermKey{}, tan.min_eigenvalue, 0.0, false};
  out.push_back(inst);
  return out;
}

double matching_value(const TestFunction& f, const std::vector<TestFunction>& at) {
  for (const TestFunction& g : at) {
    if (g.kind == f.kind && (f.kind == EventKind::instability || g.key == f.key)) return g.value;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace phigamma
