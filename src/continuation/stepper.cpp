// Paper-style stepping along a path: affine step, FIRE + Newton, pressure restored by a secant
// in the box scale; network changes classified by the jump of the state.
#include "continuation/stepper.hpp"

#include <cmath>
#include <limits>

#include "mechanics/linear_response.hpp"
#include "mechanics/rattlers.hpp"
#include "minimize/relax_at_pressure.hpp"
#include "model/affine.hpp"
#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "model/stress.hpp"

namespace phigamma {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct StepState {
  Packing p;
  std::vector<Term> terms;  ///< backbone
  FloppyParticles floppy;
  Network network;          ///< canonical backbone network
  Network cell_network;     ///< the same in the primary-cell gauge (for diffs)
  Sample s;
};

StepState observe(const Packing& p, bool moduli) {
  StepState st;
  st.p = p;
  const auto all = active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), true);
  st.floppy = find_floppy_particles(p, all);
  st.terms = backbone_terms(all, st.floppy);
  st.cell_network = primary_cell_network(network_of(st.terms), p);
  st.network = canonical_network(st.cell_network, p);
  Sample& s = st.s;
  s.gamma = p.box.gamma;
  s.phi = packing_fraction(p);
  s.U = energy(st.terms);
  s.P = pressure(st.terms, p.box);
  s.Sigma = shear_stress(st.terms, p.box);
  s.contacts = count_contacts(st.network, p.shape).constraints;
  s.rattlers = st.floppy.n_rattlers;
  s.G = s.G_affine = s.G_nonaffine = s.G1 = s.G2 = s.G3 = kNaN;
  s.dphi_dgamma_P = s.curvature = s.min_eigenvalue = kNaN;
  if (moduli && !st.terms.empty()) {
    const LinearResponse lr = linear_response(p, st.terms, st.floppy);
    s.G = lr.G();
    s.G_affine = lr.G_affine();
    s.G_nonaffine = lr.G_nonaffine();
    s.min_eigenvalue = lr.min_eigenvalue;
  }
  return st;
}

double pressure_now(const Packing& p) {
  return pressure(active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), false), p.box);
}

/// Bring p to P_t at its strain: secant in ln(scale), relaxing at every trial box (the paper's
/// compress / decompress, solved to ~1e-10 P_t instead of 1e-5 so that Delta U is meaningful).
bool restore_pressure(Packing& p, double P_t, const RelaxOptions& ro) {
  const Packing base = p;
  // As the engine's corrector: 1e-10 relative, or the round-off floor of P (~1e-16 per contact
  // force of ~P: about 2e-15 absolute) at very low pressure.
  const double tol = 1e-10 * P_t + 2e-15;
  auto P_at = [&](double x, Packing& out) {
    out = base;
    apply_scaling(out, std::exp(x));
    const RelaxResult rr = relax(out, ro);
    return rr.converged ? pressure_now(out) : kNaN;
  };
  Packing trial;
  double x0 = 0, P0 = P_at(0, trial);
  if (std::abs(P0 - P_t) <= tol) {
    p = trial;
    return true;
  }
  // First trial: a tiny dilation (dP/dln scale ~ -k, so 1e-10 moves P by ~1e-10, enough for the
  // secant; a large one would unjam a packing at P_t = 1e-7).
  double x1 = P0 > P_t ? 1e-10 : -1e-10;
  double P1 = P_at(x1, trial);
  for (int it = 0; it < 60 && std::isfinite(P1); ++it) {
    if (std::abs(P1 - P_t) <= tol) {
      p = trial;
      return true;
    }
    double x2 = P1 != P0 ? x1 + (P_t - P1) * (x1 - x0) / (P1 - P0) : x1 * 2;
    // Keep the secant within a factor 2 of the current bracket scale (P is kinked at changes).
    const double lim = std::max(4 * std::abs(x1 - x0), 1e-9);
    x2 = std::clamp(x2, x1 - lim, x1 + lim);
    x0 = x1;
    P0 = P1;
    x1 = x2;
    P1 = P_at(x1, trial);
  }
  return false;
}

/// Kind from the network difference: removed only - contact_open, added only - contact_close,
/// retyped only - type_change; mixed changes (a rattler caged as another contact opens, or a
/// jump) are named after the larger of the added and removed sets.
EventKind kind_of(const NetworkDiff& d) {
  if (d.added.empty() && d.removed.empty()) return EventKind::type_change;
  return d.added.size() >= d.removed.size() ? EventKind::contact_close : EventKind::contact_open;
}

}  // namespace

PathResult run_stepper(const Packing& start, const StepperOptions& opt) {
  PathResult res;
  Packing p = start;
  {
    const RelaxResult rr = relax(p, opt.relax);
    if (!rr.converged || !rr.jammed || (opt.kind == PathKind::pressure && !restore_pressure(p, opt.P_target, opt.relax))) {
      res.message = "the start state does not relax to a jammed state";
      res.final_state = p;
      return res;
    }
  }
  StepState cur = observe(p, opt.moduli);
  auto begin_family = [&](const StepState& st, int start_event) {
    FamilyRecord f;
    f.id = static_cast<int>(res.families.size());
    f.path = opt.kind;
    f.network = st.network;
    f.signature = signature(st.network);
    f.start_event = start_event;
    f.tau_start = f.tau_end = path_parameter(st.p, opt.kind);
    f.first_state = st.p;
    f.curvature = kNaN;
    f.G0 = f.eta = f.G0_err = f.eta_err = f.G0_na = f.eta_na = kNaN;
    f.samples.push_back(st.s);
    res.families.push_back(std::move(f));
  };
  auto close_family = [&](int end_event) {
    FamilyRecord& f = res.families.back();
    f.end_event = end_event;
    f.reset_ranges();
    for (const Sample& x : f.samples) f.extend_ranges(x.gamma, x.phi, x.P);
    // Curvature of phi_P(gamma) from the second difference of three samples around the middle.
    const auto& s = f.samples;
    if (opt.kind == PathKind::pressure && s.size() >= 3) {
      const std::size_t m = s.size() / 2;
      const double h1 = s[m].gamma - s[m - 1].gamma, h2 = s[m + 1].gamma - s[m].gamma;
      f.curvature = 2 * ((s[m + 1].phi - s[m].phi) / h2 - (s[m].phi - s[m - 1].phi) / h1) / (h1 + h2);
    }
    f.klass = !std::isfinite(f.curvature) ? "undetermined" : f.curvature > 0 ? "upward" : "downward";
  };
  begin_family(cur, -1);
  const double dir = opt.tau_end >= path_parameter(p, opt.kind) ? 1.0 : -1.0;
  double smooth_dU = 0;  // Delta U of the last step without a network change
  while (dir * (opt.tau_end - path_parameter(cur.p, opt.kind)) > 1e-14) {
    if (opt.observer && !opt.observer(path_parameter(cur.p, opt.kind), static_cast<int>(res.events.size()))) {
      res.message = "stopped by the observer";
      break;
    }
    const double tau = path_parameter(cur.p, opt.kind);
    const double h = std::min(opt.step, std::abs(opt.tau_end - tau));
    Packing q = cur.p;
    if (opt.kind == PathKind::gamma) {
      scale_to_phi(q, tau + dir * h);
    } else {
      apply_shear(q, dir * h);
    }
    // Pressure paths: the sheared state may be unjammed at its box; FIRE on the enthalpy (box
    // free) brings it back to P_t without passing through unjammed states, the secant polishes P.
    const RelaxResult rr = opt.kind == PathKind::pressure ? relax_at_pressure(q, opt.P_target, opt.relax)
                                                          : relax(q, opt.relax);
    bool ok = (rr.converged || (opt.kind == PathKind::pressure && rr.max_force < 1e-9)) && rr.jammed;
    if (ok && opt.kind == PathKind::pressure) ok = relax(q, opt.relax).converged && restore_pressure(q, opt.P_target, opt.relax);
    if (!ok) {
      res.message = rr.jammed ? "relaxation failed after a step" : "the packing unjammed";
      break;
    }
    ++res.steps;
    StepState nxt = observe(q, opt.moduli);
    const double dU = nxt.s.U - cur.s.U;
    if (nxt.network != cur.network) {
      const bool is_jump = std::abs(dU - smooth_dU) > opt.jump_tol * std::max(std::abs(cur.s.U), std::abs(nxt.s.U));
      EventRecord e;
      const NetworkDiff d = diff(cur.cell_network, nxt.cell_network);
      e.kind = kind_of(d);
      e.point = !is_jump;
      e.tau = path_parameter(nxt.p, opt.kind);
      e.gamma = cur.s.gamma;
      e.phi = cur.s.phi;
      e.P = cur.s.P;
      e.gamma_after = nxt.s.gamma;
      e.phi_after = nxt.s.phi;
      e.P_after = nxt.s.P;
      e.dU = nxt.s.U - cur.s.U;
      e.dSigma = nxt.s.Sigma - cur.s.Sigma;
      e.dG = nxt.s.G - cur.s.G;
      e.dphi = nxt.s.phi - cur.s.phi;
      e.added = d.added;
      e.removed = d.removed;
      e.retyped = d.retyped;
      e.before = cur.p;
      e.after = nxt.p;
      e.family_before = res.families.back().id;
      e.family_after = e.family_before + 1;
      res.events.push_back(std::move(e));
      close_family(static_cast<int>(res.events.size()) - 1);
      begin_family(nxt, static_cast<int>(res.events.size()) - 1);
    } else {
      res.families.back().samples.push_back(nxt.s);
      smooth_dU = dU;
    }
    res.families.back().tau_end = path_parameter(nxt.p, opt.kind);
    cur = std::move(nxt);
  }
  close_family(-1);
  res.completed = dir * (opt.tau_end - path_parameter(cur.p, opt.kind)) <= 1e-14;
  res.final_state = cur.p;
  return res;
}

}  // namespace phigamma
