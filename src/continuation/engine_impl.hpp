// Internal to the continuation engine (engine*.cpp): the Engine class, its state type Point and
// the checks its parts share. The interface is continuation/engine.hpp.
#pragma once

#include "continuation/engine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

#include "analysis/linear_fit.hpp"
#include "analysis/root_bracket.hpp"
#include "continuation/frozen_network.hpp"
#include "continuation/stress_dilatancy.hpp"
#include "continuation/test_functions.hpp"
#include "mechanics/linear_response.hpp"
#include "minimize/fire.hpp"
#include "minimize/packing_objective.hpp"
#include "minimize/relax_at_pressure.hpp"
#include "minimize/saddle_step.hpp"
#include "model/crossings.hpp"
#include "model/energy.hpp"
#include "model/stress.hpp"
#include "model/neighbour_list.hpp"
#include "protocols/compression.hpp"

namespace phigamma::engine_internal {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A corrected state of the current family with everything the step logic needs.
struct Point {
  Packing p;
  double tau = 0;
  FrozenEvaluation e;
  Tangent t;
  std::vector<TestFunction> tests;
};

using TestKey = std::pair<int, TermKey>;
inline TestKey key_of(const TestFunction& f) {
  return {static_cast<int>(f.kind), f.kind == EventKind::instability ? TermKey{} : f.key};
}
/// Whether a test function of f's key is in the event set.
inline bool listed_in(const TestFunction& f, const std::vector<TestFunction>& set) {
  return std::any_of(set.begin(), set.end(), [&](const TestFunction& g) { return key_of(g) == key_of(f); });
}

/// Tolerance below which a test function counts as crossed (round-off of distances ~1e-15).
constexpr double kInstabilityEps = 1e-12;
inline double crossing_eps(const TestFunction& f) { return f.kind == EventKind::instability ? kInstabilityEps : 1e-14; }
/// Rates of term test functions (distance per unit tau, O(1) on the maps' paths) at or below this
/// are round-off of the tangent solve (1e-17 .. 1e-15 seen), not a direction.
constexpr double kRoundoffRate = 1e-12;

/// The true energy (all contacts, not a frozen network) at p, rattlers aside: max |force| and
/// the largest contact force |V'| (no contact: infinite force), and P.
struct TrueBalance {
  double max_force = std::numeric_limits<double>::infinity();
  double scale = 0;
  double P = 0;
};
inline TrueBalance true_balance(const Packing& p, const std::vector<char>* rattler = nullptr) {
  TrueBalance out;
  const auto terms = active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), false);
  if (terms.empty()) return out;
  Eigen::VectorXd g = gradient(terms, p.n_dof());
  for (int i = 0; rattler != nullptr && i < p.N(); ++i) {
    if (!(*rattler)[i]) continue;
    g[p.dof_x(i)] = g[p.dof_y(i)] = 0;
    if (p.dof_theta(i) >= 0) g[p.dof_theta(i)] = 0;
  }
  for (const Term& t : terms) out.scale = std::max(out.scale, std::abs(t.dV));
  out.max_force = g.cwiseAbs().maxCoeff();
  out.P = pressure(terms, p.box);
  return out;
}

/// Force balance of the true energy: max |force| <= 1e-9 of the largest contact force (+1e-13).
inline bool balanced_state(const Packing& p, const std::vector<char>* rattler = nullptr) {
  const TrueBalance b = true_balance(p, rattler);
  return b.max_force <= 1e-9 * b.scale + 1e-13;
}

/// Every test function of a family's first state (but the instability) on the valid side.
inline bool starts_valid(const Point& pt) {
  return std::none_of(pt.tests.begin(), pt.tests.end(), [](const TestFunction& f) {
    return f.kind != EventKind::instability && f.value < -crossing_eps(f);
  });
}

class Engine {
 public:
  Engine(const EngineOptions& opt) : m_opt(opt) {}

  PathResult run(const Packing& start);

 private:
  // --- the path
  /// The path's first state: start brought to force balance and onto the path (P = P_t for
  /// pressure paths) on its own family, which becomes the current one; nothing (message set) if
  /// that fails.
  std::optional<Point> start_point(const Packing& start);
  /// The direction of the path and its targets from cur: grid samples in path order and the
  /// pressure targets.
  void set_targets(const Point& cur);
  /// Samples in (cur, nxt]: solved on the family, without test functions (the step as a whole
  /// has been checked for events), so that dense samples cost one corrector each; after the
  /// first, each is predicted by extrapolation from the states before it (a 1e-4 step from
  /// its neighbours rather than from cur: the corrector needs one or two iterations).
  /// Each is checked against the true energy: a contact that closes and reopens inside the
  /// step shows up there, and the step is then retried shorter. False, with nothing recorded, if
  /// a sample shows that the step is not clean.
  bool sample_step(const Point& cur, const Point& nxt);
  /// Samples that fall before the event at ev, solved from cur.
  void sample_before(const Point& cur, const Point& ev);
  /// Pressure targets of gamma paths (the samples and the stop) that P crosses between a and b, in
  /// path order: landed on by regula falsi in tau (P is smooth on the family), solved from a, and
  /// recorded as samples. Each target is taken once, at its first crossing. Returns the state at
  /// the stop pressure if the path reaches it there (targets beyond it are left).
  std::optional<Point> land_pressures(const Point& a, const Point& b);
  /// The test functions of cur that nxt has crossed (valid at cur, invalid at nxt), and whether
  /// another dips below zero in between (a cubic Hermite through the values and rates: a double
  /// crossing inside the step).
  struct Crossings {
    std::vector<const TestFunction*> crossed;
    bool dip = false;
  };
  Crossings crossings(const Point& cur, const Point& nxt) const;
  /// Other test functions at zero at the event state ev join the event set (e.g. the other contacts
  /// of a particle becoming a rattler), and so does the twin of an end-end contact in it.
  void join_simultaneous(const Point& ev, std::vector<TestFunction>& set) const;
  // --- states of the current family
  /// The state of the family at tau, predicted from base and corrected; `correction` (if given)
  /// receives max |q - q_predicted|.
  std::optional<Packing> solve_at(const Point& base, double tau, double* correction = nullptr,
                                  bool quick_floor = false);
  /// The corrector from the predicted state p, with the path parameter set to tau exactly;
  /// `correction`: how far it moved the state; `quick_floor`: see FrozenNetwork::correct.
  std::optional<Packing> correct_at(Packing p, double tau, double* correction = nullptr, bool quick_floor = false);
  /// The family's state at tau, predicted by polynomial extrapolation of the states `history`
  /// (in path order, the last ones closest to tau; two or three are used) instead of a tangent.
  std::optional<Packing> solve_extrapolated(const std::vector<const Point*>& history, double tau);
  /// A sample state at tau (no tangent, no test functions): predicted from the single state of
  /// `history` by its tangent, or by extrapolation from several; nothing if the corrector fails
  /// or the state is not balanced with the true energy (a contact closed on the way).
  std::optional<Point> solve_sample(const std::vector<const Point*>& history, double tau);
  /// Samples at `taus` (inside the accepted step cur -> nxt) by polynomial interpolation; see
  /// EngineOptions::interpolate_samples. False if that is not possible or not accurate enough.
  bool interpolated_samples(const Point& cur, const Point& nxt, const std::vector<double>& taus,
                            std::vector<Sample>& out);
  /// The point of a solved state: evaluation, tangent, test functions. Without `with_stability`
  /// the instability test function is NaN (no lambda_min: the root finder of a term's event needs
  /// only that term's value and rate).
  Point make_point(Packing p, bool with_stability = true);
  /// The point of p on family fam, whose evaluation at p is e.
  Point point_on(const FrozenNetwork& fam, Packing p, FrozenEvaluation e, bool with_stability) const;
  bool balanced(const Packing& p) const { return balanced_state(p, &m_fam->floppy().rattler); }
  /// How far p is from a state of the path with the true energy: max |force| (rattlers aside)
  /// over the largest contact force, and for pressure paths also |P - P_t| / P_t.
  double true_imbalance(const Packing& p) const {
    const TrueBalance b = true_balance(p, &m_fam->floppy().rattler);
    const double force = b.max_force / b.scale;
    return m_opt.kind == PathKind::pressure ? std::max(force, std::abs(b.P - m_opt.P_target) / m_opt.P_target) : force;
  }
  /// A state with its evaluation only (no tangent, no test functions), for samples.
  Point light_point(Packing p, double tau) {
    Point pt;
    pt.tau = tau;
    pt.e = evaluation(p);
    pt.p = std::move(p);
    return pt;
  }
  void set_family(const FrozenNetwork& fam) {
    m_fam.emplace(fam);
    m_last_solve.valid = false;
  }
  /// m_fam->evaluate(p), taken from the corrector if p is the state correct_at() returned last.
  FrozenEvaluation evaluation(const Packing& p) const {
    const LastSolve& l = m_last_solve;
    if (l.valid && p.box.L == l.box.L && p.box.gamma == l.box.gamma && p.q == l.q) return l.e;
    return m_fam->evaluate(p);
  }
  FrozenNetwork family_of(const Packing& p) const {
    return FrozenNetwork::of_state(p, FrozenNetwork::kForceFreeOverlap, m_opt.linear_algebra);
  }
  FloppyParticles floppy_of(const Packing& p, const std::vector<Term>& terms) const {
    RattlerOptions ro;
    ro.linear_algebra = m_opt.linear_algebra;
    return find_floppy_particles(p, terms, ro);
  }
  /// Linear response with the family's linear algebra.
  static LinearResponseOptions response_options(const FrozenNetwork& fam) {
    LinearResponseOptions o;
    o.linear_algebra = fam.is_sparse() ? LinearAlgebra::sparse : LinearAlgebra::dense;
    return o;
  }
  // --- records
  /// The sample at pt; min_eigenvalue: lambda_min of fam at pt if already computed (NaN: compute it).
  Sample sample(const Point& pt, const FrozenNetwork& fam, double min_eigenvalue = kNaN);
  void add_sample(FamilyRecord& f, const Point& pt) { add_sample(f, pt, sample(pt, *m_fam)); }
  /// A sample of the current family at pt.
  void record_sample(const Point& pt) { add_sample(m_res.families.back(), pt); }
  void add_sample(FamilyRecord& f, const Point& pt, Sample s) {
    f.samples.push_back(std::move(s));
    if (m_opt.keep_sample_states) f.sample_states.push_back(pt.p);
  }
  void begin_family(const Point& pt, int start_event);
  /// Close the current family at pt. `fold`: pt is where the family loses stability; there the
  /// linear-response G diverges (lambda_min -> 0), so the end sample is left out of the fits.
  void end_family(const Point& pt, int end_event, bool fold = false);
  double linear_G(const Packing& p, const FrozenNetwork& fam);
  /// The record of an event of `kind` at pt (the state before the change), in the current family.
  EventRecord event_at(const Point& pt, EventKind kind) const {
    EventRecord rec;
    rec.kind = kind;
    rec.tau = pt.tau;
    rec.before = pt.p;
    rec.gamma = pt.p.box.gamma;
    rec.phi = packing_fraction(pt.p);
    rec.P = pt.e.P;
    rec.family_before = m_res.families.back().id;
    return rec;
  }
  /// Complete an event record with the state after it (in the current family) and the changes
  /// from the state before (U0, S0, G0, old_network), and append it.
  void push_event(EventRecord rec, const Point& after, double U0, double S0, double G0,
                  const Network& old_network);
  // --- events
  /// Root of f between base and tau_hi. `family_ends`: the corrector found no state of the family
  /// just past the returned parameter, so the sign change there is the end of the family (a fold
  /// the step jumped over onto another branch), not a root of f.
  struct Root {
    double tau = 0;
    bool family_ends = false;
    std::optional<Packing> state;  ///< the family's state at tau, if the root finder solved there
  };
  /// The root of test function f (of base.tests) between base and hi, where it has crossed.
  Root locate(const Point& base, const TestFunction& f, const Point& hi);
  Root locate_root(const Point& base, const TestFunction& f, const Point& hi, std::map<double, Packing>& solved);
  Point locate_fold(const Point& cur, double tau_fail);
  /// The change at ev (test functions `set` at their roots) and the state after it; false if the
  /// path ends there. `slider_loaded`: see EventRecord::slider_loaded.
  bool resolve(const Point& ev, const std::vector<TestFunction>& set, Point& next, bool slider_loaded = false);
  bool relax_rattlers(Packing& p);
  /// Relax from `past` (just past a jump change) onto a stable family, which becomes the current
  /// one; false if none is found (message set) or the packing unjammed (m_res.unjammed).
  bool relax_after_jump(Packing& past);
  /// How one relaxation after a jump ended: on a stable family, unjammed, on a saddle of its
  /// family (the corrector converged, lambda_min <= 0; past is the corrected state and the
  /// family current), or with no usable state.
  enum class Settled { stable, unjammed, saddle, failed };
  /// One relaxation of relax_after_jump: method 0 the path's own (FIRE on the enthalpy for
  /// pressure paths, at the fixed box otherwise), method 1 the fallback.
  Settled settle_after_jump(Packing& past, int method);
  /// Step p off a saddle of the current family along its unstable mode (saddle_step on the true
  /// energy, enthalpy on pressure paths); false if there is no such step.
  bool step_off_saddle(Packing& p) const;
  bool cage_rattler(Point& cur, const Point& caged);
  /// Record a jump change into an unjammed state (`past`, relaxed; possible on fixed-gamma paths,
  /// where the new state's phi_J can be above phi) and end the path on it.
  void push_unjamming(EventRecord rec, const Packing& past, double U0, double S0, double G0);
  double dir() const { return m_dir; }
  double step_limit(const Point& pt) const;
  static double instability_value(const Point& pt) {
    for (const TestFunction& f : pt.tests) {
      if (f.kind == EventKind::instability) return f.value;
    }
    return kNaN;
  }
  /// Distance in tau from pt to the zero of lambda_min, extrapolated from the previous accepted
  /// state (near a fold lambda_min^2 falls linearly); infinite unless lambda_min falls.
  double lambda_zero_distance(const Point& pt) const {
    const double lam = instability_value(pt);
    if (!(std::isfinite(m_prev_lambda) && lam > 0 && m_prev_lambda > lam)) return kInf;
    return std::abs(pt.tau - m_prev_tau) * lam * lam / (m_prev_lambda * m_prev_lambda - lam * lam);
  }
  /// Is a state inside the step (cur, nxt] with lambda_min `lam` unstable while both ends are
  /// stable? A network with a soft (near-quartic) mode has, besides the path's minimum, a mirror
  /// minimum and the saddle between them, all with the same contacts; from a long step the
  /// corrector can converge on either (N = 16, R = 2, P = 1e-6, seed 4: a 9e-3 step in gamma
  /// ended on the mirror minimum, the event located inside it on the saddle, lambda_min
  /// -2.5e-7 against +5e-7). The step is then retried shorter. NaN (not computed) is not.
  bool left_branch(const Point& cur, double lam, const Point& nxt) const {
    return lam < -kInstabilityEps &&
           instability_value(cur) > 0 && instability_value(nxt) > 0 && retriable(cur, nxt);
  }
  /// A step that may still be retried shorter when it looks wrong: longer than 1e3 locate_tol.
  bool retriable(const Point& cur, const Point& nxt) const {
    return std::abs(nxt.tau - cur.tau) > 1e3 * m_opt.locate_tol;
  }
  /// Is the event state ev past the boundary of a test function that is not in its event set (by
  /// more than 100x its crossing tolerance: a zero-force contact flickers by round-off)? Then
  /// that function crossed twice inside the step (cur, nxt] - out and back in, seen at neither
  /// end - and its first root, earlier than the event, went unseen (the line of the N = 6, R = 2
  /// map of seed 3, 21 x 41 grid: a 1e-2 step from gamma = 0.472861 crossed 24 functions; three
  /// contacts of the network opened and closed again inside it, so the event located at 0.477990
  /// was a state with three springs in tension, max |force| 1.4e-7 at P0 = 1e-7, past a
  /// contact_open at 0.476956 and a jump at 0.477221). The step is retried shorter, down to 1e3
  /// locate_tol, as for left_branch.
  bool passed_unseen_root(const Point& cur, const Point& ev, const std::vector<TestFunction>& set,
                          const Point& nxt) const {
    if (!retriable(cur, nxt)) return false;
    return std::any_of(ev.tests.begin(), ev.tests.end(), [&](const TestFunction& f) {
      if (f.kind == EventKind::instability || f.value >= -100 * crossing_eps(f)) return false;
      return !listed_in(f, set);
    });
  }

  EngineOptions m_opt;
  std::optional<FrozenNetwork> m_fam;
  PathResult m_res;
  double m_dir = 1.0;
  std::vector<std::pair<double, Packing>> m_family_states;  // accepted states of the current family
  double m_prev_lambda = std::numeric_limits<double>::quiet_NaN();  // lambda_min one step back
  double m_prev_tau = 0;
  std::vector<double> m_samples;    // the path's sample parameters, in path order
  std::size_t m_next_sample = 0;    // the first of m_samples not yet recorded
  std::vector<double> m_p_samples;  // pressure targets not yet landed on (gamma paths)
  /// Cagings in a row that left the rattler a rattler (no event; see cage_rattler).
  static constexpr int kQuietCagings = 10;
  int m_quiet_cagings = 0;
  /// The last state correct_at() returned, with the evaluation the corrector ended on (identical
  /// to m_fam->evaluate of it): most corrected states are evaluated next.
  struct LastSolve {
    bool valid = false;
    Eigen::VectorXd q;
    Box box;
    FrozenEvaluation e;
  } m_last_solve;
};

}  // namespace phigamma::engine_internal
