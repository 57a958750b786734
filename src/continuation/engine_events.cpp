// The continuation engine, events: roots of the test functions, folds, and point or jump
// changes (including rattler cagings) with their records.
#include "continuation/engine_impl.hpp"

namespace phigamma::engine_internal {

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

}  // namespace phigamma::engine_internal
