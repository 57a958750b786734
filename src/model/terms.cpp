// Enumeration and evaluation of the endpoint-sum terms.
#include "model/terms.hpp"

#include <algorithm>
#include <cmath>

namespace phigamma {

Term evaluate_term(const Packing& p, const TermKey& key, Projection mode, int end, bool hessian) {
  const double tA = p.theta(key.A), tB = p.theta(key.B);
  std::vector<Eigen::Vector2d> axes(p.N(), Eigen::Vector2d(1, 0));
  axes[key.A] = {std::cos(tA), std::sin(tA)};
  axes[key.B] = {std::cos(tB), std::sin(tB)};
  return evaluate_term(p, axes, key, mode, end, hessian);
}

Term evaluate_term(const Packing& p, const std::vector<Eigen::Vector2d>& axes, const TermKey& key,
                   Projection mode, int end, bool hessian) {
  Term t;
  evaluate_term(p, axes, key, mode, end, hessian, t);
  return t;
}

void evaluate_term(const Packing& p, const std::vector<Eigen::Vector2d>& axes, const TermKey& key, Projection mode,
                   int end, bool hessian, Term& t) {
  t.key = key;
  t.sigma = 0.5 * (p.sigma[key.A] + p.sigma[key.B]);
  t.d = p.centre(key.B) - p.centre(key.A) + p.box.shift(key.shift.m1, key.shift.m2);
  t.theta_A = p.theta(key.A);
  t.theta_B = p.theta(key.B);
  t.u_A = axes[key.A];
  t.u_B = axes[key.B];
  const bool disk = p.shape == Shape::disk;
  // Disks: l = 0 gives r = |d| through the clamped branch.
  const Projection m = disk ? Projection::clamped : mode;
  focus_segment(t.d, t.u_A, t.u_B, p.half_length[key.A], p.half_length[key.B], disk ? 1 : key.a, m,
                disk ? 1 : end, hessian, t.g);
  const SpringLaw law{p.epsilon};
  t.V = law.extended_energy(t.g.r, t.sigma);
  t.dV = law.extended_slope(t.g.r, t.sigma);
  t.d2V = law.extended_curvature(t.sigma);
  t.dof_A = {p.dof_x(key.A), p.dof_y(key.A), p.dof_theta(key.A)};
  t.dof_B = {p.dof_x(key.B), p.dof_y(key.B), p.dof_theta(key.B)};
}

namespace {

/// u_i = (cos theta_i, sin theta_i) of every particle, in a buffer of this thread: the minimisers
/// and the corrector evaluate terms at every step, and an allocation per evaluation was a
/// measurable part of their cost.
const std::vector<Eigen::Vector2d>& axes_buffer(const Packing& p) {
  thread_local std::vector<Eigen::Vector2d> u;
  u.resize(p.N());
  for (int i = 0; i < p.N(); ++i) {
    const double th = p.theta(i);
    u[i] = {std::cos(th), std::sin(th)};
  }
  return u;
}

/// Calls f(key) for every term key of the pair images whose centres are within reach + skin.
template <class F>
void for_each_term_key(const Packing& p, const std::vector<PairImage>& pairs, double skin, F&& f) {
  for (const PairImage& pi : pairs) {
    const LatticeShift t = pi.shift, mt{-t.m1, -t.m2};
    const double reach = p.reach(pi.i) + p.reach(pi.j) + skin;
    const Eigen::Vector2d d = p.centre(pi.j) - p.centre(pi.i) + p.box.shift(t.m1, t.m2);
    if (d.squaredNorm() >= reach * reach) continue;
    if (p.shape == Shape::disk) {
      f(TermKey{pi.i, pi.j, 0, t}, d);
      continue;
    }
    for (int a : {1, -1}) f(TermKey{pi.i, pi.j, a, t}, d);
    for (int a : {1, -1}) f(TermKey{pi.j, pi.i, a, mt}, Eigen::Vector2d(-d));
  }
}

/// Cheap test of r < sigma_AB for one term (automatic projection), before building the Term.
bool is_touching(const Packing& p, const std::vector<Eigen::Vector2d>& axes, const TermKey& k,
                 const Eigen::Vector2d& d) {
  const double lA = p.half_length[k.A], sigma = 0.5 * (p.sigma[k.A] + p.sigma[k.B]);
  const Eigen::Vector2d w = d + (k.a * p.half_length[k.B]) * axes[k.B];
  const double s = std::clamp(w.dot(axes[k.A]), -lA, lA);
  return (w - s * axes[k.A]).squaredNorm() < sigma * sigma;
}

}  // namespace

std::vector<Term> candidate_terms(const Packing& p, const std::vector<PairImage>& pairs,
                                  bool hessian, double skin) {
  std::vector<Term> out;
  out.reserve(pairs.size() * 4);
  const auto& axes = axes_buffer(p);
  for_each_term_key(p, pairs, skin, [&](const TermKey& k, const Eigen::Vector2d&) {
    out.push_back(evaluate_term(p, axes, k, Projection::automatic, 0, hessian));
  });
  return out;
}

std::vector<Term> active_terms(const Packing& p, const std::vector<PairImage>& pairs, bool hessian) {
  std::vector<Term> out;
  active_terms(p, pairs, hessian, out);
  return out;
}

void active_terms(const Packing& p, const std::vector<PairImage>& pairs, bool hessian, std::vector<Term>& out) {
  out.clear();
  const auto& axes = axes_buffer(p);
  for_each_term_key(p, pairs, 0.0, [&](const TermKey& k, const Eigen::Vector2d& d) {
    if (!is_touching(p, axes, k, d)) return;
    Term t = evaluate_term(p, axes, k, Projection::automatic, 0, hessian);
    // The full evaluation decides (same arithmetic up to round-off at r = sigma exactly).
    if (SpringLaw::is_active(t.g.r, t.sigma)) out.push_back(std::move(t));
  });
}

std::vector<Term> frozen_terms(const Packing& p, const std::vector<TermState>& network, bool hessian) {
  std::vector<Term> out;
  frozen_terms(p, network, hessian, out);
  return out;
}

void frozen_terms(const Packing& p, const std::vector<TermState>& network, bool hessian, std::vector<Term>& out) {
  out.resize(network.size());
  const auto& axes = axes_buffer(p);
  for (std::size_t k = 0; k < network.size(); ++k) {
    const TermState& s = network[k];
    evaluate_term(p, axes, s.key, s.interior ? Projection::interior : Projection::clamped, s.end, hessian, out[k]);
  }
}

}  // namespace phigamma
