// Predictor-corrector continuation with event location on the frozen network of each family.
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

namespace phigamma {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Weight of node a in the Lagrange polynomial through the nodes t[0..n) at x.
double lagrange_weight(const double* t, std::size_t n, std::size_t a, double x) {
  double w = 1;
  for (std::size_t b = 0; b < n; ++b) {
    if (b != a) w *= (x - t[b]) / (t[a] - t[b]);
  }
  return w;
}

/// A corrected state of the current family with everything the step logic needs.
struct Point {
  Packing p;
  double tau = 0;
  FrozenEvaluation e;
  Tangent t;
  std::vector<TestFunction> tests;
};

using TestKey = std::pair<int, TermKey>;
TestKey key_of(const TestFunction& f) {
  return {static_cast<int>(f.kind), f.kind == EventKind::instability ? TermKey{} : f.key};
}
/// Whether a test function of f's key is in the event set.
bool listed_in(const TestFunction& f, const std::vector<TestFunction>& set) {
  return std::any_of(set.begin(), set.end(), [&](const TestFunction& g) { return key_of(g) == key_of(f); });
}

/// Tolerance below which a test function counts as crossed (round-off of distances ~1e-15).
constexpr double kInstabilityEps = 1e-12;
double crossing_eps(const TestFunction& f) { return f.kind == EventKind::instability ? kInstabilityEps : 1e-14; }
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
TrueBalance true_balance(const Packing& p, const std::vector<char>* rattler = nullptr) {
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
bool balanced_state(const Packing& p, const std::vector<char>* rattler = nullptr) {
  const TrueBalance b = true_balance(p, rattler);
  return b.max_force <= 1e-9 * b.scale + 1e-13;
}

/// Every test function of a family's first state (but the instability) on the valid side.
bool starts_valid(const Point& pt) {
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

std::optional<Packing> Engine::solve_at(const Point& base, double tau, double* correction, bool quick_floor) {
  Packing p = base.p;
  FrozenNetwork::predict(p, m_opt.kind, base.t, tau - base.tau);
  return correct_at(std::move(p), tau, correction, quick_floor);
}

std::optional<Packing> Engine::correct_at(Packing p, double tau, double* correction, bool quick_floor) {
  if (m_opt.kind == PathKind::gamma) {
    scale_to_phi(p, tau);
  } else {
    p.box.gamma = tau;
  }
  const Eigen::VectorXd predicted = p.q;
  m_last_solve.valid = false;
  const CorrectorResult c = m_fam->correct(p, m_opt.kind, m_opt.P_target, &m_last_solve.e, quick_floor);
  m_res.corrector_iterations += c.iterations;
  if (!c.converged) return std::nullopt;
  m_last_solve.valid = true;
  m_last_solve.q = p.q;
  m_last_solve.box = p.box;
  if (correction) *correction = (p.q - predicted).cwiseAbs().maxCoeff();
  return p;
}

std::optional<Packing> Engine::solve_extrapolated(const std::vector<const Point*>& history, double tau) {
  const std::size_t n = std::min<std::size_t>(3, history.size());
  const Point* const* h = history.data() + history.size() - n;
  std::array<double, 3> t{};
  for (std::size_t a = 0; a < n; ++a) t[a] = h[a]->tau;
  Packing p = h[n - 1]->p;
  p.q.setZero();
  p.box.L = 0;
  p.box.gamma = 0;
  for (std::size_t a = 0; a < n; ++a) {
    const double w = lagrange_weight(t.data(), n, a, tau);
    p.q += w * h[a]->p.q;
    p.box.L += w * h[a]->p.box.L;
    p.box.gamma += w * h[a]->p.box.gamma;
  }
  return correct_at(std::move(p), tau, nullptr, true);
}

std::optional<Point> Engine::solve_sample(const std::vector<const Point*>& history, double tau) {
  // Samples are recorded, not decided on: the corrector may stop at the first step without gain.
  const auto sp = history.size() < 2 ? solve_at(*history.back(), tau, nullptr, true) : solve_extrapolated(history, tau);
  if (!sp || !balanced(*sp)) return std::nullopt;
  return light_point(*sp, tau);
}

bool Engine::interpolated_samples(const Point& cur, const Point& nxt, const std::vector<double>& taus,
                                  std::vector<Sample>& out) {
  if (!m_opt.interpolate_samples || m_opt.kind != PathKind::gamma || m_opt.detail != SampleDetail::basic ||
      m_opt.keep_sample_states || m_fam->floppy().n_rattlers > 0) {
    return false;
  }
  constexpr int n = 9;  // degree 8: on N = 6 compressions the checks agree to 1e-12 .. 1e-15
  if (taus.size() < 2 * n) return false;  // solving them costs less
  std::array<double, n> t{}, P{}, U{}, S{};
  const double a = cur.tau, b = nxt.tau;
  for (int i = 0; i < n; ++i) t[i] = a + (b - a) * 0.5 * (1 - std::cos(M_PI * i / (n - 1)));
  t[0] = a;
  t[n - 1] = b;
  std::vector<Point> nodes;
  nodes.reserve(n);
  std::vector<const Point*> history{&cur};
  for (int i = 1; i + 1 < n; ++i) {
    std::optional<Point> node = solve_sample(history, t[i]);
    if (!node) return false;
    nodes.push_back(std::move(*node));
    history.push_back(&nodes.back());
  }
  for (int i = 0; i < n; ++i) {
    const FrozenEvaluation& e = i == 0 ? cur.e : i == n - 1 ? nxt.e : nodes[i - 1].e;
    P[i] = e.P;
    U[i] = e.U;
    S[i] = e.Sigma;
  }
  auto lagrange = [&](const std::array<double, n>& y, double x) {
    double v = 0;
    for (int i = 0; i < n; ++i) v += lagrange_weight(t.data(), n, i, x) * y[i];
    return v;
  };
  // Check at the samples nearest the middles of the first two node intervals (the interpolation
  // error on these nodes is largest near the ends), solved from the neighbouring nodes.
  const double tol = 1e-10;
  const double S_scale = std::max(*std::max_element(S.begin(), S.end()), -*std::min_element(S.begin(), S.end()));
  for (int i = 0; i < 2; ++i) {
    const double mid = 0.5 * (t[i] + t[i + 1]);
    const double tau = *std::min_element(taus.begin(), taus.end(), [&](double x, double y) {
      return std::abs(x - mid) < std::abs(y - mid);
    });
    history.assign({&cur, &nodes[0], &nodes[1]});
    const std::optional<Point> check = solve_sample(history, tau);
    if (!check) return false;
    if (std::abs(lagrange(P, tau) - check->e.P) > tol * std::abs(check->e.P) ||
        std::abs(lagrange(U, tau) - check->e.U) > tol * std::abs(check->e.U) ||
        std::abs(lagrange(S, tau) - check->e.Sigma) > tol * S_scale) {
      return false;
    }
  }
  Sample s = sample(cur, *m_fam);  // gamma, contacts, rattlers (the family's); NaN moduli
  for (double tau : taus) {
    s.phi = tau;
    s.P = lagrange(P, tau);
    s.U = lagrange(U, tau);
    s.Sigma = lagrange(S, tau);
    out.push_back(s);
  }
  return true;
}

Point Engine::make_point(Packing p, bool with_stability) {
  FrozenEvaluation e = evaluation(p);
  return point_on(*m_fam, std::move(p), std::move(e), with_stability);
}

Point Engine::point_on(const FrozenNetwork& fam, Packing p, FrozenEvaluation e, bool with_stability) const {
  Point pt;
  pt.tau = path_parameter(p, m_opt.kind);
  pt.e = std::move(e);
  pt.t = fam.tangent(p, m_opt.kind, pt.e, with_stability);
  pt.tests = test_functions(p, fam, pt.e, pt.t);
  pt.p = std::move(p);
  return pt;
}

double Engine::linear_G(const Packing& p, const FrozenNetwork& fam) {
  const FrozenEvaluation e = fam.evaluate(p);
  return linear_response(p, e.terms, fam.floppy(), response_options(fam)).G();
}

Sample Engine::sample(const Point& pt, const FrozenNetwork& fam, double min_eigenvalue) {
  Sample s;
  const FrozenEvaluation& e = pt.e;  // of this family at pt.p (rattlers, which may have moved since, do not enter)
  s.gamma = pt.p.box.gamma;
  s.phi = packing_fraction(pt.p);
  s.P = e.P;
  s.U = e.U;
  s.Sigma = e.Sigma;
  s.contacts = fam.constraints();
  s.rattlers = fam.floppy().n_rattlers;
  s.G = s.G_affine = s.G_nonaffine = s.G1 = s.G2 = s.G3 = kNaN;
  s.dphi_dgamma_P = s.curvature = kNaN;
  s.min_eigenvalue = kNaN;
  if (m_opt.detail == SampleDetail::basic) return s;
  s.min_eigenvalue = std::isnan(min_eigenvalue) ? fam.stability(pt.p, m_opt.kind, e) : min_eigenvalue;
  const LinearResponse lr = linear_response(pt.p, e.terms, fam.floppy(), response_options(fam));
  s.G = lr.G();
  s.G_affine = lr.G_affine();
  s.G_nonaffine = lr.G_nonaffine();
  s.dphi_dgamma_P = lr.dphi_dgamma_P();
  if (m_opt.detail != SampleDetail::decomposition) return s;
  const DilatancyTerms d = stress_dilatancy_terms(pt.p, fam);
  if (d.valid) {
    s.G1 = d.G1;
    s.G2 = d.G2;
    s.G3 = d.G3;
    s.curvature = d.d2phi_dgamma2_P;
  }
  return s;
}

void Engine::begin_family(const Point& pt, int start_event) {
  FamilyRecord f;
  f.id = static_cast<int>(m_res.families.size());
  f.path = m_opt.kind;
  f.network = canonical_network(m_fam->network(), pt.p);
  f.signature = signature(f.network);
  f.start_event = start_event;
  if (start_event >= 0) m_res.events[start_event].family_after = f.id;
  f.tau_start = f.tau_end = pt.tau;
  f.first_state = pt.p;
  if (m_opt.sample_family_ends) add_sample(f, pt);
  m_res.families.push_back(std::move(f));
  m_family_states.clear();
  m_family_states.emplace_back(pt.tau, pt.p);
  m_prev_lambda = kNaN;
}

void Engine::end_family(const Point& pt, int end_event, bool fold) {
  FamilyRecord& f = m_res.families.back();
  f.end_event = end_event;
  f.tau_end = pt.tau;
  if (m_opt.sample_family_ends && (f.samples.empty() || f.samples.back().gamma != pt.p.box.gamma ||
                                   f.samples.back().phi != packing_fraction(pt.p))) {
    add_sample(f, pt);
  }
  m_family_states.emplace_back(pt.tau, pt.p);
  // Ranges over the samples and the end states.
  f.reset_ranges();
  for (const Sample& x : f.samples) f.extend_ranges(x.gamma, x.phi, x.P);
  for (const auto& [tau, p] : m_family_states) f.extend_ranges(p.box.gamma, packing_fraction(p), m_fam->evaluate(p).P);
  // Curvature of phi_P(gamma) near the middle of the family.
  f.curvature = kNaN;
  if (m_opt.family_curvature) {
    const double mid = 0.5 * (f.tau_start + f.tau_end);
    const auto it = std::min_element(m_family_states.begin(), m_family_states.end(), [&](const auto& a, const auto& b) {
      return std::abs(a.first - mid) < std::abs(b.first - mid);
    });
    const DilatancyTerms d = stress_dilatancy_terms(it->second, *m_fam);
    if (d.valid) f.curvature = d.d2phi_dgamma2_P;
  }
  f.klass = !std::isfinite(f.curvature) ? "undetermined" : f.curvature > 0 ? "upward" : "downward";
  f.G0 = f.eta = f.G0_err = f.eta_err = f.G0_na = f.eta_na = kNaN;
  if (m_opt.kind == PathKind::gamma) {
    // Followed in pressure: G = G0 + eta P and G_nonaffine = G0' + eta' P over the samples.
    std::vector<double> P, G, Gna;
    const std::size_t fitted = fold && m_opt.sample_family_ends ? f.samples.size() - 1 : f.samples.size();
    for (std::size_t k = 0; k < fitted; ++k) {
      const Sample& s = f.samples[k];
      P.push_back(s.P);
      G.push_back(s.G);
      Gna.push_back(s.G_nonaffine);
    }
    const LinearFit g = linear_fit(P, G), na = linear_fit(P, Gna);
    if (g.valid) {
      f.G0 = g.intercept;
      f.eta = g.slope;
      f.G0_err = g.intercept_err;
      f.eta_err = g.slope_err;
    }
    if (na.valid) {
      f.G0_na = na.intercept;
      f.eta_na = na.slope;
    }
  }
  m_family_states.clear();
}

Engine::Root Engine::locate(const Point& base, const TestFunction& f, const Point& hi) {
  std::map<double, Packing> solved;  // the states the root finder found, by parameter
  Root root = locate_root(base, f, hi, solved);
  if (const auto it = solved.find(root.tau); it != solved.end()) root.state = std::move(it->second);
  return root;
}

Engine::Root Engine::locate_root(const Point& base, const TestFunction& f, const Point& hi,
                                 std::map<double, Packing>& solved) {
  const TestKey key = key_of(f);
  std::vector<double> failed;  // parameters where the corrector found no state
  const double eps = crossing_eps(f);
  // Every evaluated parameter with a positive value: the valid side for the second stage.
  std::vector<double> positive;
  std::map<double, ValueRate> seen;  // value and d value / d tau at the evaluated parameters
  // Trial states are predicted from the valid state closest to the root found so far: near a
  // singular point (all contacts opening at unjamming, a fold) a predictor from the far base
  // leaves the corrector's basin and a failure there would pass for the end of the family.
  Point near = base;
  // f's value and rate at a state of the family (infinite if the pair is no longer a candidate).
  auto lookup = [&](const Point& pt) -> ValueRate {
    for (const TestFunction& g : pt.tests) {
      if (key_of(g) == key) return {g.value, g.has_rate ? g.rate : kNaN};
    }
    return {std::numeric_limits<double>::infinity(), kNaN};
  };
  auto value = [&](double tau) -> ValueRate {
    std::optional<Packing> p = solve_at(near, tau);
    if (!p) {  // no converged state of the family: beyond its end
      failed.push_back(tau);
      return seen[tau] = {-1.0, kNaN};
    }
    solved[tau] = *p;
    Point pt = make_point(std::move(*p), f.kind == EventKind::instability);
    pt.tau = tau;
    const ValueRate v = lookup(pt);
    if (std::isfinite(v.value) && v.value > 0) {
      positive.push_back(tau);
      if (m_dir * (tau - near.tau) > 0) near = std::move(pt);
    }
    return seen[tau] = v;
  };
  auto shifted = [&](double tau) {
    ValueRate v = value(tau);
    v.value += eps;
    return v;
  };
  // Crossings are detected at -eps, so that a term at its boundary within round-off counts on the
  // valid side. Stage 1 brackets the root of value + eps, which is a sign change on the step even
  // when the value starts at -eps < value <= 0 (a term just added at a point change); if value + eps
  // is already <= 0 at the base, the event is at the base. Stage 2 moves to the root of the value
  // itself (the physical event): stage 1 alone put slowly moving terms eps / rate past it.
  // Both stages take Newton steps on the test function's rate along the tangent (bisection where
  // that fails): the step was sized so that the root is near, and a few solves bracket it. The
  // first bracket's ends are the known states, base and hi.
  const ValueRate f_base = seen[base.tau] = lookup(base);
  if (f_base.value > 0) positive.push_back(base.tau);
  const ValueRate at_base{f_base.value + eps, f_base.rate};
  if (at_base.value <= 0) return {base.tau, false, {}};
  ValueRate at_hi = seen[hi.tau] = lookup(hi);
  at_hi.value += eps;
  const auto b1 = newton_bracket(shifted, base.tau, at_base, hi.tau, at_hi, m_opt.locate_tol);
  if (!b1) return {base.tau, false, {}};
  double valid = m_dir > 0 ? b1->first : b1->second;  // the family still holds there
  const double invalid = m_dir > 0 ? b1->second : b1->first;
  if (std::find(failed.begin(), failed.end(), invalid) != failed.end()) return {valid, true, {}};
  // The bracket is locate_tol wide, so a fast term can still be rate * locate_tol from its
  // root there, which a fresh force evaluation sees: one Newton step in tau onto the root, kept
  // if the value there is zero within round-off.
  // Never past the end of the step: where the value at the bracket is far from zero (a test
  // function that jumps across the bracket), the linear step can leave the step, and the root of
  // the family's smooth continuation found there is no event of this step (N = 6, R = 2 line of
  // P_end seed 7: a type change placed at gamma = 0.151 from the step 0.0371 .. 0.0448; the path
  // skipped that stretch, and a grid sample in it, solved from 0.0371, failed).
  auto onto_root = [&](double tau) {
    const ValueRate v = seen.at(tau);
    if (!(v.value > 0) || !(m_dir * v.rate < 0)) return tau;
    const double t2 = tau + v.value / std::abs(v.rate) * m_dir;
    if (m_dir * (t2 - hi.tau) > 0) return tau;
    const double v2 = value(t2).value;
    return v2 > -eps && v2 < v.value ? t2 : tau;
  };
  const ValueRate at_valid = seen.at(valid);
  if (at_valid.value > 0) return {onto_root(valid), false, {}};
  // The value root lies before `valid`: bracket it from the closest positive evaluation before.
  double from = kNaN;
  for (double t : positive) {
    if (m_dir * (valid - t) > 0 && (!std::isfinite(from) || m_dir * (t - from) > 0)) from = t;
  }
  if (!std::isfinite(from)) return {valid, false, {}};
  const auto b2 = newton_bracket(value, from, seen.at(from), valid, at_valid, m_opt.locate_tol);
  if (b2) {
    valid = m_dir > 0 ? b2->first : b2->second;
    if (std::find(failed.begin(), failed.end(), m_dir > 0 ? b2->second : b2->first) != failed.end()) return {valid, true, {}};
  }
  return {onto_root(valid), false, {}};
}

Point Engine::locate_fold(const Point& cur, double tau_fail) {
  // Bisection between the last accepted state and a parameter past the fold on "the corrector
  // holds the family there on its stable branch": converged with 0 < lambda_min <= lambda_min of
  // the last good state. Past a fold (saddle-node) there is no state nearby; a solution far away
  // or on the unstable branch fails the eigenvalue test. Each trial is predicted from the latest
  // good state, whose tangent stays accurate as the fold is approached (it diverges only as
  // 1/lambda_min).
  Point lo = cur;
  auto valid = [&](double tau) -> std::optional<Point> {
    const std::optional<Packing> p = solve_at(lo, tau);
    if (!p) return std::nullopt;
    Point pm = make_point(*p);
    pm.tau = tau;
    const double lam = instability_value(pm);
    if (!(lam > 0 && lam <= instability_value(lo) * (1 + 1e-6))) return std::nullopt;
    return pm;
  };
  // The failed step may have been refused short of the fold (a large correction): move on by
  // doubling steps until no state of the family is found.
  double hi = tau_fail;
  for (int k = 0; k < 60; ++k) {
    std::optional<Point> v = valid(hi);
    if (!v) break;
    const double step = hi - lo.tau;
    lo = std::move(*v);
    hi = lo.tau + 2 * step;
  }
  while (std::abs(hi - lo.tau) > m_opt.locate_tol) {
    const double mid = 0.5 * (lo.tau + hi);
    if (std::optional<Point> v = valid(mid)) {
      lo = std::move(*v);
    } else {
      hi = mid;
    }
  }
  return lo;
}

double Engine::step_limit(const Point& pt) const {
  // Step so that the nearest approaching test function is overshot by about half its distance:
  // then the bracket is short and the root finder has little to do.
  double h = m_opt.max_step;
  for (const TestFunction& f : pt.tests) {
    if (!f.has_rate || !(f.rate < 0) || f.value <= 0) continue;
    h = std::min(h, 1.5 * f.value / (-f.rate));
  }
  // The instability function has no rate: near a fold lambda_min^2 falls linearly, so extrapolate
  // it from the previous accepted state and stay within half the distance to its zero (else a
  // long step can jump over the fold onto the unstable branch).
  if (const double dist = lambda_zero_distance(pt); std::isfinite(dist)) h = std::min(h, std::max(0.5 * dist, 1e-9));
  return std::max(h, 10 * m_opt.min_step);
}

/// Does a cubic Hermite interpolant through (g0, r0) and (g1, r1) on [0, h] dip below zero?
bool hermite_dips(double g0, double r0, double g1, double r1, double h) {
  if (g0 <= 0 || g1 <= 0) return false;
  for (int k = 1; k < 16; ++k) {
    const double s = k / 16.0;
    const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
    const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
    if (h00 * g0 + h10 * h * r0 + h01 * g1 + h11 * h * r1 < 0) return true;
  }
  return false;
}

bool Engine::relax_rattlers(Packing& p) {
  // Rattlers are frozen in the family problem; push them out of any overlap with all other
  // particles held fixed (they carry no load, so the backbone is unaffected).
  const auto& rattler = m_fam->floppy().rattler;
  if (std::none_of(rattler.begin(), rattler.end(), [](char r) { return r != 0; })) return true;
  const auto terms = active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), false);
  bool touched = false;
  for (const Term& t : terms) touched |= rattler[t.key.A] || rattler[t.key.B];
  if (!touched) return true;
  NeighbourList nl;
  Eigen::VectorXd inv_m = inverse_masses(p);
  for (int i = 0; i < p.N(); ++i) {
    if (rattler[i]) continue;
    inv_m[p.dof_x(i)] = inv_m[p.dof_y(i)] = 0;
    if (p.dof_theta(i) >= 0) inv_m[p.dof_theta(i)] = 0;
  }
  // Only the rattlers move, so the energy that is left is the energy of the caged rattlers.
  const double U_backbone = m_fam->evaluate(p).U;
  FireOptions fo;
  fo.force_tol = 1e-14;
  fo.max_iterations = 200000;
  Eigen::VectorXd q = p.q;
  auto f = gradient_objective(p, nl);
  auto masked = [&](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    const double u = f(x, g);
    g = g.cwiseProduct(inv_m.cwiseSign());  // forces on frozen particles do not count
    return u;
  };
  fo.energy_tol = U_backbone + 1e-28 * p.N();
  fire_minimize(masked, q, inv_m, fo);
  p.q = q;
  // The rattlers fit if their own contacts carry no energy (to overlaps ~1e-14): summed over
  // those terms alone, not as U - U_backbone, whose round-off (~1e-16 U) allowed 1e-10 overlaps.
  std::vector<Term> caged;
  for (Term& t : active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), false)) {
    if (rattler[t.key.A] || rattler[t.key.B]) caged.push_back(std::move(t));
  }
  return energy(caged) < 1e-28 * p.N();
}

bool Engine::cage_rattler(Point& cur, const Point& caged) {
  double lo = cur.tau, hi = caged.tau;
  Point at_lo = cur;
  Point at_hi = caged;  // rattlers relaxed into their (too small) cage
  while (std::abs(hi - lo) > m_opt.locate_tol) {
    const double mid = 0.5 * (lo + hi);
    std::optional<Packing> p = solve_at(cur, mid);
    if (!p) break;
    // Start the rattlers from where they were at lo.
    const auto& rattler = m_fam->floppy().rattler;
    for (int i = 0; i < p->N(); ++i) {
      if (!rattler[i]) continue;
      p->set_centre(i, at_lo.p.centre(i) + (p->centre(i) - at_lo.p.centre(i)));
      p->set_theta(i, at_lo.p.theta(i));
    }
    Point pm = make_point(*p);
    if (relax_rattlers(pm.p)) {
      lo = mid;
      at_lo = std::move(pm);
    } else {
      hi = mid;
      at_hi = std::move(pm);
    }
  }
  // At lo the rattler still fits, touching its cage: the true contacts there define the network.
  EventRecord rec = event_at(at_lo, EventKind::contact_close);
  const double U0 = at_lo.e.U, S0 = at_lo.e.Sigma;
  const Network old_network = primary_cell_network(m_fam->network(), at_lo.p);
  // The cage closes between lo and hi (< locate_tol apart). At hi the rattler, relaxed to force
  // balance, presses on every wall of its cage (at lo it touches only the wall FIRE stopped at):
  // those contacts, and any within round-off of touching, form the new network.
  Packing touching = at_hi.p;
  FrozenNetwork fam2 = family_of(touching);
  {
    const auto all = candidate_terms(touching, find_pair_images(touching, 0.0, PairSearch::automatic), true);
    std::vector<Term> near;
    for (const Term& t : all) {
      if (t.g.r < t.sigma * (1 + 1e-9)) near.push_back(t);
    }
    FloppyParticles floppy = floppy_of(touching, near);
    Network backbone = network_of(backbone_terms(near, floppy));
    fam2 = FrozenNetwork(touching, std::move(backbone), std::move(floppy), m_opt.linear_algebra);
  }
  const bool stable = fam2.stability(touching, m_opt.kind, fam2.evaluate(touching)) > 1e-12;
  // The new network takes every pair within 1e-9 sigma of touching, and the corrector can pull
  // one that does not touch into tension, past its contact_open boundary: then the state is no
  // state of that family, and the caging is a jump (R = 2 P_end map of seed 14, gamma =
  // 0.354943: a pair 1.4e-11 into tension, max |force| 9.9e-12 with the true energy).
  FrozenEvaluation at_end;  // the corrector's evaluation of its final state
  const bool point = stable && fam2.correct(touching, m_opt.kind, m_opt.P_target, &at_end).converged &&
                     starts_valid(point_on(fam2, touching, std::move(at_end), false));
  if (point) {
    // A rattler pressed on its cage that stays a rattler changes no term of the network: the
    // family goes on (the disk map recorded 9 such "point changes" that changed nothing, and
    // whether the caging that followed ~3e-11 later was one with them depended on the steps).
    // At most kQuietCagings in a row, so that a cage that closes again at once cannot make the
    // path crawl by locate_tol.
    const NetworkDiff dd = diff(old_network, primary_cell_network(fam2.network(), touching));
    if (dd.added.empty() && dd.removed.empty() && dd.retyped.empty() && m_quiet_cagings < kQuietCagings) {
      ++m_quiet_cagings;
      set_family(fam2);
      cur = make_point(touching);
      return true;
    }
  }
  // An event: G of the old family (a linear response, not needed above), and the family ends.
  const double G0 = linear_G(at_lo.p, *m_fam);
  end_family(at_lo, static_cast<int>(m_res.events.size()));
  Point np;
  if (point) {
    set_family(fam2);
    np = make_point(touching);
    rec.point = true;
  } else {
    // The caged state is no stable state of either network: a jump change, relaxed as the others
    // are (with their fallbacks and saddle steps, and recorded if it unjams).
    Packing after = caged.p;
    if (!relax_after_jump(after)) {
      if (m_res.unjammed) push_unjamming(std::move(rec), after, U0, S0, G0);
      return false;
    }
    np = make_point(after);
    rec.point = false;
  }
  m_quiet_cagings = 0;
  push_event(std::move(rec), np, U0, S0, G0, old_network);
  cur = std::move(np);
  begin_family(cur, static_cast<int>(m_res.events.size()) - 1);
  return true;
}

void Engine::push_unjamming(EventRecord rec, const Packing& past, double U0, double S0, double G0) {
  rec.point = false;
  rec.after = past;
  rec.gamma_after = past.box.gamma;
  rec.phi_after = packing_fraction(past);
  const auto terms = active_terms(past, find_pair_images(past, 0.0, PairSearch::automatic), false);
  rec.P_after = pressure(terms, past.box);
  rec.dU = energy(terms) - U0;
  rec.dSigma = -S0;
  rec.dG = -G0;
  rec.dphi = rec.phi_after - rec.phi;
  m_res.events.push_back(std::move(rec));
  m_res.final_state = past;
}

void Engine::push_event(EventRecord rec, const Point& after, double U0, double S0, double G0,
                        const Network& old_network) {
  rec.after = after.p;
  rec.gamma_after = after.p.box.gamma;
  rec.phi_after = packing_fraction(after.p);
  rec.P_after = after.e.P;
  rec.dU = after.e.U - U0;
  if (!rec.point) {
    // A jump change relaxes from jump_offset past the event: bring the new state back to the
    // event's tau along its own family (to O(jump_offset^2)), so that dU is the discontinuity at
    // the event and not also the work of the path over the offset (at fixed gamma P A / phi x 1e-6,
    // larger than the energy released by 105 of the 463 jumps of the N = 6, R = 2 map). At force
    // balance dU/dtau = A (Sigma dgamma/dtau - 2 P dln lambda/dtau).
    const double dU_dtau = after.p.box.area() * (after.e.Sigma * after.t.dgamma - 2.0 * after.e.P * after.t.dlnlambda);
    rec.dU -= (after.tau - rec.tau) * dU_dtau;
  }
  rec.dSigma = after.e.Sigma - S0;
  rec.dG = linear_G(after.p, *m_fam) - G0;
  rec.dphi = rec.phi_after - rec.phi;
  const NetworkDiff dd = diff(old_network, primary_cell_network(m_fam->network(), after.p));
  rec.added = dd.added;
  rec.removed = dd.removed;
  rec.retyped = dd.retyped;
  m_res.events.push_back(std::move(rec));
}

bool Engine::relax_after_jump(Packing& past) {
  // Pressure paths: FIRE on the enthalpy (box free) relaxes and restores P_t in one go; if that
  // ends on a state whose family the corrector cannot hold, fall back to the paper's way: relax at
  // fixed box, then the compression protocol. Other paths relax at their fixed box; if that ends
  // where no stable family holds, they relax again with the soft-mode slides. Without them FIRE
  // can crawl for its 2e6 iterations along a nearly flat valley (a rod almost free to slide,
  // curvature ~1e-11 and a residual force of 2e-12 .. 6e-12 along it) and stop short of the
  // corrector's 1e-12: 60 columns of the twenty 41 x 101 R = 2 maps of seeds 1-20 ended there.
  // Only those relaxations change; the slides stay off otherwise (see EngineOptions::relax).
  // Pressure paths have no slides here: given them (fixed box and compression with the slides),
  // 4 of the 9 jamming lines of those maps that stopped early went on, but the slow N = 16, R = 2,
  // P = 1e-5 path of seed 3 went on past its failed jump to an instability that the event checks
  // cannot re-solve 1e-8 before it (lambda_min 6e-6 at the event), as with the slides always on.
  // That event is no fold: a rod of its family is a slider whose axial (gauge) mode stiffens and
  // carries a growing force, which Newton cannot remove, and the family ends where the residual
  // passes the corrector's 1e-12 (README "Algorithms", the soft-mode slide).
  // Where both methods end on a saddle of their family (the first is kept), the state is stepped
  // off it (step_off_saddle) and relaxed again by the method that found it. Only paths that
  // stopped there before change.
  const Packing start = past;
  struct Saddle {
    Packing state;
    FrozenNetwork family;
    int method;
  };
  std::optional<Saddle> saddle;
  // Where FIRE stopped if it failed: on the enthalpy (pressure paths), else with the slides.
  std::optional<Packing> fire_end;
  const int fire_end_method = m_opt.kind == PathKind::pressure ? 0 : 1;
  for (int method = 0; method < 2; ++method) {
    past = start;
    const Settled s = settle_after_jump(past, method);
    if (s == Settled::stable) return true;
    if (s == Settled::unjammed) return false;
    if (s == Settled::saddle && !saddle) saddle = Saddle{past, *m_fam, method};
    if (s == Settled::failed && method == fire_end_method) fire_end = past;
  }
  if (!saddle) {
    // Neither relaxation finished (FIRE crawled for millions of steps on both): trust-region
    // Newton (on the enthalpy for pressure paths) from where FIRE stopped, and off its saddle as
    // below if it ends on one. Only paths that used to stop here change.
    if (!fire_end) return false;
    past = *fire_end;
    const Settled s = settle_after_jump(past, 2);
    if (s != Settled::saddle) return s == Settled::stable;
    saddle = Saddle{past, *m_fam, 2};
  }
  past = saddle->state;
  set_family(saddle->family);
  return step_off_saddle(past) && settle_after_jump(past, saddle->method) == Settled::stable;
}

Engine::Settled Engine::settle_after_jump(Packing& past, int method) {
  RelaxResult rr;
  if (m_opt.kind == PathKind::pressure && method == 0) {
    rr = relax_at_pressure(past, m_opt.P_target, m_opt.relax);
  } else if (method == 2) {
    rr = m_opt.kind == PathKind::pressure ? relax_at_pressure_trust_region(past, m_opt.P_target, m_opt.relax)
                                          : relax_trust_region(past, m_opt.relax);
  } else {
    RelaxOptions ro = m_opt.relax;
    if (m_opt.kind != PathKind::pressure && method == 1) ro.soft_mode_slides = true;
    rr = relax(past, ro);
    if (rr.converged && m_opt.kind == PathKind::pressure) {
      const CompressionResult cr = compress_to_pressure(past, m_opt.P_target, m_opt.compression());
      rr.converged = cr.converged;
      rr.jammed = cr.converged;
      rr.message = cr.message;
      past = cr.packing;
    }
  }
  m_res.message = rr.message;
  // FIRE at fixed pressure may not reach its tolerance when the new state has collective zero
  // modes (a mechanism it keeps sliding along), nor the trust region next to a contact that
  // barely closes (its steps stall at max |dH/dx| ~1e-14 against a tolerance of 1e-14 at P_t =
  // 1e-7); the Newton corrector below is the judge.
  const bool usable = rr.converged || (method != 1 && std::isfinite(rr.max_force) && rr.max_force < 1e-9);
  if (!usable) return Settled::failed;
  if (!rr.jammed) {
    m_res.message = "the packing unjammed in a jump change";
    m_res.unjammed = true;
    return Settled::unjammed;
  }
  if (has_crossed_segments(past)) {
    m_res.message = "relaxation after a jump change produced crossed segments";
    return Settled::failed;
  }
  set_family(family_of(past));
  Packing corrected = past;
  CorrectorResult c = m_fam->correct(corrected, m_opt.kind, m_opt.P_target);
  // Another family for the corrected state: kept if its corrector converges from there and
  // `accept` agrees with the state it ends on, else the current family stays.
  auto try_family = [&](FrozenNetwork fam, auto&& accept) {
    Packing again = corrected;
    const FrozenNetwork previous = *m_fam;
    set_family(fam);
    const CorrectorResult c2 = m_fam->correct(again, m_opt.kind, m_opt.P_target);
    if (c2.converged && accept(again)) {
      corrected = again;
      c = c2;
      return;
    }
    set_family(previous);
  };
  // A rattler that FIRE left touching its cage (overlaps at the force tolerance) is pressed to
  // zero overlap by the corrector: those contacts carry no force; the family is re-derived
  // without them (the particle is a rattler of it).
  if (c.converged) {
    FrozenNetwork without = family_of(corrected);
    if (without.network().terms.size() != m_fam->network().terms.size()) {
      try_family(std::move(without), [](const Packing&) { return true; });
    }
  }
  const double stab = c.converged ? m_fam->stability(corrected, m_opt.kind, m_fam->evaluate(corrected)) : kNaN;
  if (c.converged && stab > 0) {
    // FIRE can leave a pair touching within round-off, which of_state() drops as force-free;
    // if the path closes it, its test function starts past the boundary (value < -eps) and
    // the crossing is never seen (N = 16, R = 2, P = 1e-3, seed 3: an overlap of 2e-14 grew
    // to 6e-3 on one family). Then the family is re-derived keeping every touching term.
    // The same holds a pair of the family that the corrector has pulled into tension, past its
    // contact_open boundary: re-derived, the family loses it. Where that family is unstable, the
    // state is a saddle of the true energy that FIRE stopped on within its tolerance (R = 2 P_end
    // map of seed 10, gamma = 0.628954: a contact_open jump relaxed back onto its own network,
    // the pair in tension by 1e-12 in distance and lambda_min -1.3e-7 without it; the line
    // followed the tensile family to gamma = 0.6407, P up to 1.2 % above P0), and it is stepped
    // off as the other saddles are.
    if (!starts_valid(make_point(corrected))) {
      const FrozenNetwork touching = FrozenNetwork::of_state(corrected, 0.0, m_opt.linear_algebra);
      std::optional<Packing> saddle_state;
      try_family(touching, [&](const Packing& q) {
        const double s = m_fam->stability(q, m_opt.kind, m_fam->evaluate(q));
        if (!(s > 0)) saddle_state = q;
        return s > 0 && starts_valid(make_point(q));
      });
      if (saddle_state) {
        set_family(touching);
        past = *saddle_state;
        m_res.message = "no stable family after a jump change";
        return Settled::saddle;
      }
    }
    // The corrector and the pressure restoration move the backbone with the rattlers frozen (or
    // carried affinely), which can leave a rattler overlapping its cage: settled there as at
    // every accepted step, so that the family's first state is force balanced with the true
    // energy (R = 2 P_end map of seed 6, gamma = 0.462708: max |force| 1.5e-9, P 8e-4 above P0).
    // One that no longer fits is caged from the first step on, as after any accepted state.
    relax_rattlers(corrected);
    past = corrected;
    m_res.message.clear();
    return Settled::stable;
  }
  m_res.message = "no stable family after a jump change";
  if (!c.converged) return Settled::failed;
  past = corrected;
  return Settled::saddle;
}

bool Engine::step_off_saddle(Packing& p) const {
  const Tangent mode = m_fam->unstable_mode(p, m_opt.kind, m_fam->evaluate(p));
  if (mode.v.size() == 0) return false;
  auto moved = [&](double a) {
    Packing s = p;
    FrozenNetwork::predict(s, m_opt.kind, mode, a);
    return s;
  };
  auto objective = [&](double a) {
    const Packing s = moved(a);
    if (has_crossed_segments(s)) return kInf;
    const double U = energy(active_terms(s, find_pair_images(s, 0.0, PairSearch::automatic), false));
    return m_opt.kind == PathKind::pressure ? U + m_opt.P_target * s.box.area() : U;
  };
  const double a = saddle_step(objective, moved);
  if (std::isnan(a)) return false;
  Packing s = moved(a);
  if (has_crossed_segments(s)) return false;
  p = std::move(s);
  return true;
}

bool Engine::resolve(const Point& ev, const std::vector<TestFunction>& set, Point& next, bool slider_loaded) {
  // The roots of the set are within simultaneous_tol, where their order is round-off (it made
  // the name of the same change depend on the steps in 12 columns of the N = 6, R = 2 map): the
  // event is named by the first kind present of contact_open, contact_close, type_change, and a
  // term event simultaneous with an instability names it (at unjamming on a fixed-phi path every
  // contact opens where lambda_min touches zero).
  EventKind kind = EventKind::instability;
  for (const TestFunction& f : set) {
    if (f.kind != EventKind::instability && (kind == EventKind::instability || f.kind < kind)) kind = f.kind;
  }
  EventRecord rec = event_at(ev, kind);
  rec.slider_loaded = slider_loaded;
  const double U0 = ev.e.U, S0 = ev.e.Sigma, G0 = linear_G(ev.p, *m_fam);
  const Network old_network = primary_cell_network(m_fam->network(), ev.p);
  bool instability = false;
  for (const TestFunction& f : set) instability |= f.kind == EventKind::instability;

  bool point = false;
  std::optional<FrozenNetwork> fam2;
  if (!instability) {
    // The new network: remove opened terms, add closed ones, flip retyped ones.
    std::map<TermKey, TermState> terms;
    for (const TermState& s : m_fam->network().terms) terms[s.key] = s;
    for (const TestFunction& f : set) {
      const Term t = evaluate_term(ev.p, f.key, Projection::automatic, 0, false);
      if (f.kind == EventKind::contact_open) {
        terms.erase(f.key);
      } else if (f.kind == EventKind::contact_close) {
        terms[f.key] = t.state();
      } else {
        TermState& s = terms[f.key];
        if (s.interior) {
          s.interior = false;
          s.end = t.g.s_star >= 0 ? 1 : -1;
        } else {
          s.interior = true;
          s.end = 0;
        }
      }
    }
    Network net;
    for (const auto& [k, s] : terms) net.terms.push_back(s);
    const auto frozen = frozen_terms(ev.p, net.terms, true);
    FloppyParticles floppy = floppy_of(ev.p, frozen);
    Network backbone = network_of(backbone_terms(frozen, floppy));
    // network_of() re-derives projection states from the geometry; keep the intended ones.
    std::map<TermKey, TermState> intended = terms;
    for (TermState& s : backbone.terms) s = intended[s.key];
    fam2.emplace(ev.p, std::move(backbone), std::move(floppy), m_opt.linear_algebra);
    const FrozenEvaluation e2 = fam2->evaluate(ev.p);
    const double stab = fam2->stability(ev.p, m_opt.kind, e2);
    const Tangent t2 = fam2->tangent(ev.p, m_opt.kind, e2);
    // Each changed term must move off its boundary on the new network, or stay on it: a rate at
    // round-off (|rate| <= kRoundoffRate) is a term the new network holds at its boundary, e.g. a
    // contact that closes on the end of a slider and only pushes it along its axis (zero force;
    // N = 6, R = 2 map, gamma = 0.9875, phi = 0.904287: new rate +7e-17, against -2.2 on the old
    // network). Deciding those by the sign of round-off made jump changes that change nothing.
    auto leaves = [&](double rate) { return m_dir * rate > -kRoundoffRate; };
    bool consistent = true;
    for (const TestFunction& f : set) {
      if (f.kind == EventKind::contact_open) {
        if (fam2->floppy().rattler[f.key.A] || fam2->floppy().rattler[f.key.B]) continue;
        const Term t = evaluate_term(ev.p, f.key, Projection::automatic, 0, false);
        consistent &= leaves(term_rates(t, t2).r);
      } else {
        const TermState& s = intended[f.key];
        const Term t = evaluate_term(ev.p, f.key, s.interior ? Projection::interior : Projection::clamped,
                                     s.end, false);
        const TermRates r = term_rates(t, t2);
        if (f.kind == EventKind::contact_close) {
          consistent &= leaves(-r.r);
        } else if (s.interior) {
          consistent &= leaves(t.g.s_star >= 0 ? -r.s_star : r.s_star);
        } else {
          consistent &= leaves(s.end * r.s_star);
        }
      }
    }
    // Terms that leave the network without reaching their boundary - the other contacts of a
    // particle that becomes a rattler when one of its contacts opens - still carry force: the
    // state is not balanced on the new network, so this is no point change.
    {
      std::map<TermKey, char> kept;
      for (const TermState& t : fam2->network().terms) kept[t.key] = 1;
      double largest = 0;
      for (const Term& t : ev.e.terms) largest = std::max(largest, t.sigma - t.g.r);
      for (const Term& t : ev.e.terms) {
        if (!kept.count(t.key) && t.sigma - t.g.r > FrozenNetwork::kForceFreeOverlap * largest) consistent = false;
      }
    }
    point = stab > 1e-12 && consistent;
  }

  if (point) {
    set_family(*fam2);
    // Terms that joined the event within simultaneous_tol carry overlaps up to rate * 1e-10:
    // polish the state on the new network (a move of that order) so that it is force balanced
    // and on the path constraint (P = P_t) again - unless that pushes a removed term back into
    // overlap (then the event state itself is the better one).
    Packing polished = ev.p;
    const bool ok = m_fam->correct(polished, m_opt.kind, m_opt.P_target).converged &&
                    true_imbalance(polished) < true_imbalance(ev.p);
    next = make_point(ok ? polished : ev.p);
    rec.point = true;
  } else {
    // Jump change: just past the event the old family no longer exists (or is unstable); relax
    // the true energy from there and restore the path constraint.
    // Only the affine part of the step: near an instability the non-affine tangent diverges
    // (~1/lambda_min) and would throw particles through each other.
    Packing past = ev.p;
    if (m_opt.kind == PathKind::gamma) {
      scale_to_phi(past, ev.tau + m_dir * m_opt.jump_offset);
    } else {
      apply_shear(past, m_dir * m_opt.jump_offset);
    }
    if (!relax_after_jump(past)) {
      if (m_res.unjammed) push_unjamming(std::move(rec), past, U0, S0, G0);
      return false;
    }
    next = make_point(past);
    rec.point = false;
  }
  push_event(std::move(rec), next, U0, S0, G0, old_network);
  return true;
}

std::optional<Point> Engine::start_point(const Packing& start) {
  Packing p0 = start;
  {
    // Start from a force-balanced state of the true energy.
    const auto terms = active_terms(p0, find_pair_images(p0, 0.0, PairSearch::automatic), false);
    // Nearly balanced states (e.g. samples of another path) go to Newton on their own network
    // first: FIRE at P ~ 1e-7 can drift off a marginal state into an unjammed one.
    const bool unbalanced = terms.empty() || gradient(terms, p0.n_dof()).cwiseAbs().maxCoeff() > 1e-12;
    bool polished = false;
    if (unbalanced && !terms.empty()) {
      Packing q = p0;
      const FrozenNetwork f = family_of(q);
      if (f.correct(q, m_opt.kind, m_opt.P_target).converged && balanced_state(q)) {
        p0 = q;
        polished = true;
      }
    }
    if (unbalanced && !polished) {
      const RelaxResult rr = relax(p0, m_opt.relax);
      if (!rr.converged || !rr.jammed) {
        m_res.message = rr.converged ? "the start state is not jammed" : "the start state does not relax";
        m_res.final_state = p0;
        return std::nullopt;
      }
    }
  }
  // Bringing the start to the path (P = P_t) moves it: a pair a few 1e-9 from touching can close,
  // or a contact open, on the way. The family is then re-derived from the corrected state until
  // every test function of its terms is on the valid side.
  Point cur;
  for (int attempt = 0;; ++attempt) {
    set_family(family_of(p0));
    const CorrectorResult c0 = m_fam->correct(p0, m_opt.kind, m_opt.P_target);
    if (!c0.converged) {
      m_res.message = "the corrector does not converge at the start state";
      m_res.final_state = p0;
      return std::nullopt;
    }
    cur = make_point(p0);
    if (starts_valid(cur) || attempt == 4) break;
  }
  // Rattlers are frozen by the corrector, which moves their cage (P is restored to P_t): let them
  // settle in it, as at every accepted step.
  if (!relax_rattlers(cur.p)) {
    m_res.message = "a rattler of the start state does not fit its cage at P_t";
    m_res.final_state = cur.p;
    return std::nullopt;
  }
  return cur;
}

void Engine::set_targets(const Point& cur) {
  m_dir = m_opt.tau_end >= cur.tau ? 1.0 : -1.0;
  // Targets to land on exactly, in path order.
  m_samples.clear();
  for (double s : m_opt.sample_at) {
    if (m_dir * (s - cur.tau) >= 0 && m_dir * (m_opt.tau_end - s) >= 0) m_samples.push_back(s);
  }
  std::sort(m_samples.begin(), m_samples.end(), [&](double a, double b) { return m_dir * a < m_dir * b; });
  m_next_sample = 0;
  m_p_samples = m_opt.sample_pressures;
  std::sort(m_p_samples.begin(), m_p_samples.end());
}

Engine::Crossings Engine::crossings(const Point& cur, const Point& nxt) const {
  // nxt's test functions by key (a sorted vector: a map cost an allocation per test function at
  // every step); keys are unique, and a repeated one would resolve to its last entry as in a map.
  std::vector<std::pair<TestKey, const TestFunction*>> at_next;
  at_next.reserve(nxt.tests.size());
  for (const TestFunction& f : nxt.tests) at_next.emplace_back(key_of(f), &f);
  std::stable_sort(at_next.begin(), at_next.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  auto next_of = [&](const TestKey& k) -> const TestFunction* {
    const auto it = std::upper_bound(at_next.begin(), at_next.end(), k,
                                     [](const TestKey& x, const auto& e) { return x < e.first; });
    return it == at_next.begin() || std::prev(it)->first != k ? nullptr : std::prev(it)->second;
  };
  Crossings out;
  for (const TestFunction& f : cur.tests) {
    const TestFunction* g = next_of(key_of(f));
    if (g == nullptr) continue;
    const double eps = crossing_eps(f);
    if (f.value > -eps && g->value < -eps) {
      out.crossed.push_back(&f);
    } else if (f.has_rate && g->has_rate &&
               hermite_dips(f.value + eps, f.rate, g->value + eps, g->rate,
                            std::abs(nxt.tau - cur.tau)) &&
               retriable(cur, nxt)) {
      out.dip = true;
    }
  }
  return out;
}

bool Engine::sample_step(const Point& cur, const Point& nxt) {
  std::vector<double> taus;
  for (size_t k = m_next_sample; k < m_samples.size() && m_dir * (m_samples[k] - nxt.tau) <= 1e-14; ++k) {
    if (std::abs(m_samples[k] - nxt.tau) > 1e-14) taus.push_back(m_samples[k]);
  }
  std::vector<Sample> dense;
  std::vector<Point> inside;
  if (interpolated_samples(cur, nxt, taus, dense)) {
    for (Sample& s : dense) m_res.families.back().samples.push_back(std::move(s));
    m_next_sample += taus.size();
    taus.clear();  // nothing left to solve
  }
  inside.reserve(taus.size());  // the history points into it
  std::vector<double> inside_lambda;
  std::vector<const Point*> history{&cur};
  for (double tau : taus) {
    std::optional<Point> sp = solve_sample(history, tau);
    if (!sp) return false;
    // Where the detail gives lambda_min, a sample unstable between two stable ends was
    // solved onto another branch of the network (see left_branch). Only lambda_min here:
    // the moduli are computed once the step is known clean.
    inside_lambda.push_back(m_opt.detail == SampleDetail::basic ? kNaN : m_fam->stability(sp->p, m_opt.kind, sp->e));
    if (left_branch(cur, inside_lambda.back(), nxt)) return false;
    inside.push_back(std::move(*sp));
    history.push_back(&inside.back());
  }
  for (std::size_t k = 0; k < inside.size(); ++k) {
    add_sample(m_res.families.back(), inside[k], sample(inside[k], *m_fam, inside_lambda[k]));
  }
  m_next_sample += inside.size();
  while (m_next_sample < m_samples.size() && m_dir * (m_samples[m_next_sample] - nxt.tau) <= 1e-14) {
    record_sample(nxt);
    ++m_next_sample;
  }
  return true;
}

void Engine::join_simultaneous(const Point& ev, std::vector<TestFunction>& set) const {
  for (const TestFunction& f : ev.tests) {
    if (f.kind == EventKind::instability) continue;
    const bool listed = listed_in(f, set);
    // Joins the event if it reaches zero within simultaneous_tol of tau* along the tangent. A
    // term held at zero with a rate at round-off (the zero-force contact on a slider's end,
    // above) reaches nothing: it changes at its own root, if ever.
    if (!listed && f.has_rate && m_dir * f.rate < -kRoundoffRate &&
        std::abs(f.value) < m_opt.simultaneous_tol * std::abs(f.rate)) {
      set.push_back(f);
    }
  }
  // The twin of an end-end contact (A's end against B's end is also B's end against A's end,
  // with the same distance) changes with it: a slowly moving pair has roots ~1e-16 / rate
  // apart, which can exceed simultaneous_tol, and one twin alone is a phantom change.
  for (size_t k = 0, n = set.size(); k < n; ++k) {
    const TestFunction f = set[k];
    if (f.kind != EventKind::contact_open && f.kind != EventKind::contact_close) continue;
    for (const TestFunction& g : ev.tests) {
      const bool mirrored = g.kind == f.kind && g.key.A == f.key.B && g.key.B == f.key.A &&
                            g.key.shift.m1 == -f.key.shift.m1 && g.key.shift.m2 == -f.key.shift.m2;
      const bool listed = listed_in(g, set);
      const double f_now = matching_value(f, ev.tests);
      if (mirrored && !listed && std::abs(g.value - f_now) < 1e-12) set.push_back(g);
    }
  }
}

void Engine::sample_before(const Point& cur, const Point& ev) {
  while (m_next_sample < m_samples.size() && m_dir * (m_samples[m_next_sample] - ev.tau) < 0) {
    if (const auto sp = solve_at(cur, m_samples[m_next_sample])) {
      Point lp = light_point(*sp, m_samples[m_next_sample]);
      relax_rattlers(lp.p);
      record_sample(lp);
    }
    ++m_next_sample;
  }
}

std::optional<Point> Engine::land_pressures(const Point& a, const Point& b) {
  if (m_opt.kind != PathKind::gamma || b.e.P == a.e.P) return std::nullopt;
  const double stop = m_opt.stop_pressure;
  const bool rising = b.e.P > a.e.P;
  auto crossed_by = [&](double Pt) { return (a.e.P - Pt) * (b.e.P - Pt) < 0 || (b.e.P == Pt); };
  std::vector<double> targets;
  for (double Pt : m_p_samples) {
    if (crossed_by(Pt)) targets.push_back(Pt);
  }
  const bool stops = std::isfinite(stop) && crossed_by(stop);
  if (stops) targets.push_back(stop);
  std::sort(targets.begin(), targets.end(), [&](double x, double y) { return rising ? x < y : x > y; });
  targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
  for (double Pt : targets) {
    if (stops && (rising ? Pt > stop : Pt < stop)) break;
    double lo = a.tau, hi = b.tau, Plo = a.e.P, Phi = b.e.P;
    std::optional<Packing> hit;
    for (int it = 0; it < 60; ++it) {
      const double m = lo + (Pt - Plo) * (hi - lo) / (Phi - Plo);
      hit = solve_at(a, m);
      if (!hit) break;
      const double Pm = evaluation(*hit).P;
      if (std::abs(Pm - Pt) <= 1e-12 * Pt) break;
      if ((Pm - Pt) * (Plo - Pt) > 0) {
        lo = m;
        Plo = Pm;
      } else {
        hi = m;
        Phi = Pm;
      }
    }
    if (!hit) continue;
    Point hp = make_point(*hit);
    record_sample(hp);
    m_p_samples.erase(std::remove(m_p_samples.begin(), m_p_samples.end(), Pt), m_p_samples.end());
    if (stops && Pt == stop) return hp;
  }
  return std::nullopt;
}

PathResult Engine::run(const Packing& start) {
  std::optional<Point> first = start_point(start);
  if (!first) return m_res;
  Point cur = std::move(*first);
  set_targets(cur);
  begin_family(cur, -1);
  while (m_next_sample < m_samples.size() && m_samples[m_next_sample] == cur.tau) {
    record_sample(cur);
    ++m_next_sample;
  }

  double h = m_opt.max_step;
  int no_grow = 0;  // no step growth for a few steps after a rejected one
  // Where the root finder found the family to end inside the last step (see Engine::Root): the
  // next step goes there and is treated as a failed one.
  std::optional<double> family_ends_at;
  const double P_start = cur.e.P;
  while (m_dir * (m_opt.tau_end - cur.tau) > 0) {
    // A jump change can carry P past the stop pressure (the landing above needs a crossing).
    if (m_opt.kind == PathKind::gamma && std::isfinite(m_opt.stop_pressure) &&
        (cur.e.P - m_opt.stop_pressure) * (P_start - m_opt.stop_pressure) < 0) {
      m_res.completed = true;
      break;
    }
    if (m_opt.observer && !m_opt.observer(cur.tau, static_cast<int>(m_res.events.size()))) {
      m_res.message = "stopped by the observer";
      break;
    }
    if (static_cast<int>(m_res.events.size()) >= m_opt.max_events) {
      m_res.message = "event limit reached";
      break;
    }
    h = std::min({no_grow > 0 ? h : h * 2.0, step_limit(cur), m_opt.max_step});
    if (no_grow > 0) --no_grow;
    double target = cur.tau + m_dir * h;
    // With rattlers, every sample is a full step: a rattler is relaxed at each accepted state,
    // and a long step would let it hop between pockets of its cage.
    if (m_fam->floppy().n_rattlers > 0 && m_next_sample < m_samples.size() &&
        m_dir * (target - m_samples[m_next_sample]) >= 0) {
      target = m_samples[m_next_sample];
    }
    if (m_dir * (target - m_opt.tau_end) >= 0) target = m_opt.tau_end;
    if (family_ends_at) target = *std::exchange(family_ends_at, std::nullopt);
    // A rejected step: retried from cur at half its length, without growth for a few steps.
    auto reject_step = [&] {
      ++m_res.rejected_steps;
      h = 0.5 * std::abs(target - cur.tau);
      no_grow = 4;
    };
    double correction = 0;
    std::optional<Packing> trial = target == cur.tau ? std::nullopt : solve_at(cur, target, &correction);
    // A corrector that moves the state by more than half the predicted non-affine motion (plus
    // round-off) has left the predictor's neighbourhood: past a fold it can converge on another
    // branch of the frozen network, and events on the way would go unseen. Treated as a failure.
    const double predicted_motion = cur.t.v.size() > 0 ? cur.t.v.cwiseAbs().maxCoeff() * std::abs(target - cur.tau) : 0.0;
    if (trial && correction > 0.5 * predicted_motion + 1e-9) trial.reset();
    Point nxt;
    bool at_fold = false;  // nxt is the last state before a fold of the family
    bool slider_loaded = false;  // that end is no fold: see EventRecord::slider_loaded
    if (!trial) {
      reject_step();
      // Near a fold (saddle-node) of the family lambda_min^2 is linear in tau: extrapolate from
      // the last two accepted states; if the fold is closer than the failing step, it ends here.
      const double dist = lambda_zero_distance(cur);
      const bool fold_near = dist < std::max(2.0 * std::abs(target - cur.tau), 1e-9) && dist < 1e-6;
      if (!fold_near && h >= m_opt.min_step) continue;
      // Steps that fail down to min_step end the family. Where lambda_min > 0 puts its zero
      // farther than 1e-6 away, or does not fall at all over the last step (dist infinite), and
      // the family has a slider, that end is no fold: the force along the slider's axis (a gauge
      // mode of the frozen network, which Newton cannot remove) grew past the corrector's
      // tolerance (N = 16, R = 2, P = 1e-5, seed 3, gamma = 0.03323: lambda_min 6.1e-6, its zero
      // 3e-4 ahead). The jump that follows is the slide. Over the last steps before such an end,
      // ~1e-12 long, lambda_min can as well rise by round-off as fall (the same path after a
      // slide that moved the rod differently, gamma = 0.03326). Without a previous accepted
      // state of the family nothing is known of its fall, and the end is taken for a fold.
      slider_loaded = std::isfinite(m_prev_lambda) && instability_value(cur) > 0 && dist > 1e-6 &&
                      m_fam->floppy().n_sliders > 0;
      // Locate the fold to locate_tol; events between cur and the fold come first (below).
      nxt = locate_fold(cur, target);
      at_fold = true;
    } else {
      nxt = make_point(*trial);
      nxt.tau = target;  // the nominal parameter (phi recomputed from L differs in the last bits)
    }
    const Crossings cx = crossings(cur, nxt);
    const std::vector<const TestFunction*>& crossed = cx.crossed;
    // lambda_min changes sign continuously: a crossing must have been approached (its zero
    // extrapolated to within two steps), else nxt is on another branch of the network (see
    // left_branch: the saddle between mirror minima has lambda_min ~ -lambda_min / 2 of theirs)
    // and the step is retried shorter, down to 1e3 locate_tol. So is a step with a double
    // crossing (a Hermite dip) and no single one.
    const bool lambda_crossed = std::any_of(crossed.begin(), crossed.end(), [](const TestFunction* f) {
      return f->kind == EventKind::instability;
    });
    const bool unapproached = lambda_crossed && !at_fold && lambda_zero_distance(cur) > 2 * std::abs(nxt.tau - cur.tau) &&
                              retriable(cur, nxt);
    if (unapproached || (crossed.empty() && cx.dip && !at_fold)) {
      reject_step();
      continue;
    }
    if (crossed.empty()) {
      if (std::optional<Point> hp = land_pressures(cur, nxt)) {
        cur = std::move(*hp);
        m_res.completed = true;
        break;
      }
      ++m_res.steps;
      m_prev_lambda = instability_value(cur);
      m_prev_tau = cur.tau;
      if (!relax_rattlers(nxt.p)) {
        // A rattler is caged somewhere in (cur, nxt]: locate the first state where it can no
        // longer escape (bisection), and let it join the network there.
        if (!cage_rattler(cur, nxt)) break;
        h = m_opt.max_step;
        continue;
      }
      // Samples in (cur, nxt]; a sample that is not clean rejects the step.
      if (!sample_step(cur, nxt)) {
        reject_step();
        continue;
      }
      cur = std::move(nxt);
      m_quiet_cagings = 0;
      m_family_states.emplace_back(cur.tau, cur.p);
      if (at_fold) {
        // The family ends at its fold: a jump change.
        const TestFunction inst{EventKind::instability, TermKey{}, 0.0, 0.0, false};
        end_family(cur, static_cast<int>(m_res.events.size()), true);
        Point after;
        if (!resolve(cur, {inst}, after, slider_loaded)) break;
        cur = std::move(after);
        begin_family(cur, static_cast<int>(m_res.events.size()) - 1);
        h = m_opt.max_step;
      }
      continue;
    }
    // Locate every crossing; the earliest is the event, roots within simultaneous_tol join it.
    std::vector<std::pair<double, const TestFunction*>> roots;
    std::map<double, Packing> root_states;
    for (const TestFunction* f : crossed) {
      const Root root = locate(cur, *f, nxt);
      roots.emplace_back(root.tau, f);
      if (root.state) root_states.emplace(root.tau, std::move(*root.state));
      if (root.family_ends && !at_fold && (!family_ends_at || m_dir * (root.tau - *family_ends_at) < 0)) {
        family_ends_at = root.tau;
      }
    }
    std::sort(roots.begin(), roots.end(), [&](const auto& a, const auto& b) { return m_dir * a.first < m_dir * b.first; });
    const double tau_star = roots.front().first;
    // The earliest sign change is where the family ends: the step went past a fold onto another
    // branch. Step there again as a failed step, which finds the fold (or shortens the step).
    if (family_ends_at && m_dir * (*family_ends_at - tau_star) <= 0) continue;
    family_ends_at.reset();
    std::vector<TestFunction> set;
    for (const auto& [tau, f] : roots) {
      if (std::abs(tau - tau_star) <= m_opt.simultaneous_tol) set.push_back(*f);
    }
    std::optional<Packing> ps;
    if (const auto it = root_states.find(tau_star); it != root_states.end()) {
      ps = std::move(it->second);
    } else {
      ps = solve_at(cur, tau_star);
    }
    if (!ps && !at_fold) {
      family_ends_at = tau_star;  // no state at the root: as a failed step to there
      continue;
    }
    Point ev = ps ? make_point(std::move(*ps)) : cur;
    if (!at_fold && left_branch(cur, instability_value(ev), nxt)) {
      reject_step();
      continue;
    }
    // The corrector carries rattlers affinely: settle them in their cage, as at accepted steps.
    // One that no longer fits there was caged before the event: that comes first.
    if (!relax_rattlers(ev.p)) {
      if (!cage_rattler(cur, ev)) break;
      h = m_opt.max_step;
      continue;
    }
    join_simultaneous(ev, set);
    if (!at_fold && passed_unseen_root(cur, ev, set, nxt)) {
      reject_step();
      continue;
    }
    sample_before(cur, ev);
    // Pressure targets before the event; an event beyond the stop pressure is not reached.
    if (std::optional<Point> hp = land_pressures(cur, ev)) {
      cur = std::move(*hp);
      m_res.completed = true;
      break;
    }
    const bool fold = std::any_of(set.begin(), set.end(), [](const TestFunction& f) { return f.kind == EventKind::instability; });
    end_family(ev, static_cast<int>(m_res.events.size()), fold);
    Point after;
    if (!resolve(ev, set, after)) {
      cur = std::move(ev);
      break;
    }
    cur = std::move(after);
    begin_family(cur, static_cast<int>(m_res.events.size()) - 1);
    h = m_opt.max_step;
  }
  if (m_dir * (m_opt.tau_end - cur.tau) <= 0) m_res.completed = true;
  if (!m_res.families.empty() && m_res.families.back().end_event == -1 && m_fam) {
    end_family(cur, -1);
  }
  if (!m_res.unjammed) m_res.final_state = cur.p;
  return m_res;
}

}  // namespace

PathResult follow_path(const Packing& start, const EngineOptions& opt) { return Engine(opt).run(start); }

}  // namespace phigamma
