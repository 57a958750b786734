// Predictor-corrector continuation with event location on the frozen network of each family: the
// path (its start, steps, targets and the crossings of each step).
#include "continuation/engine.hpp"

#include "continuation/engine_impl.hpp"

namespace phigamma::engine_internal {

namespace {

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

}  // namespace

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

}  // namespace phigamma::engine_internal

namespace phigamma {

PathResult follow_path(const Packing& start, const EngineOptions& opt) {
  return engine_internal::Engine(opt).run(start);
}

}  // namespace phigamma
