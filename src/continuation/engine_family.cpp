// The continuation engine, states and records of the current family: the corrector, samples
// (solved or interpolated), pressure targets and the family records.
#include "continuation/engine_impl.hpp"

namespace phigamma::engine_internal {

namespace {

/// Weight of node a in the Lagrange polynomial through the nodes t[0..n) at x.
double lagrange_weight(const double* t, std::size_t n, std::size_t a, double x) {
  double w = 1;
  for (std::size_t b = 0; b < n; ++b) {
    if (b != a) w *= (x - t[b]) / (t[a] - t[b]);
  }
  return w;
}

}  // namespace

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

}  // namespace phigamma::engine_internal
