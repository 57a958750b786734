// The continuation engine, after a jump change: relaxation onto a stable family (FIRE, the
// fallback, saddle steps) and the settling of rattlers in their cages.
#include "continuation/engine_impl.hpp"

namespace phigamma::engine_internal {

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
    // off as the other saddles are. A saddle needs a negative lambda_min: where the family without
    // the pair is singular (its stability matrix does not factorise, lambda_min -inf), there is
    // no mode to step off along, and the family with the pair is kept (N = 64, R = 1.5, seed 56
    // of n64_R15 at P = 2.6e-7: taken for a saddle, its relaxations stalled and the path ended).
    if (!starts_valid(make_point(corrected))) {
      const FrozenNetwork touching = FrozenNetwork::of_state(corrected, 0.0, m_opt.linear_algebra);
      std::optional<Packing> saddle_state;
      try_family(touching, [&](const Packing& q) {
        const double s = m_fam->stability(q, m_opt.kind, m_fam->evaluate(q));
        if (s < 0 && std::isfinite(s)) saddle_state = q;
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

}  // namespace phigamma::engine_internal
