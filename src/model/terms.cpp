// Enumeration and evaluation of the endpoint-sum terms.
#include "model/terms.hpp"

namespace phigamma {

Term evaluate_term(const Packing& p, const TermKey& key, Projection mode, int end, bool hessian) {
  Term t;
  t.key = key;
  t.sigma = 0.5 * (p.sigma[key.A] + p.sigma[key.B]);
  t.d = p.centre(key.B) - p.centre(key.A) + p.box.shift(key.shift.m1, key.shift.m2);
  t.theta_A = p.theta(key.A);
  t.theta_B = p.theta(key.B);
  const bool disk = p.shape == Shape::disk;
  // Disks: l = 0 gives r = |d| through the clamped branch.
  const Projection m = disk ? Projection::clamped : mode;
  t.g = focus_segment(t.d, t.theta_A, t.theta_B, p.half_length[key.A], p.half_length[key.B],
                      disk ? 1 : key.a, m, disk ? 1 : end, hessian);
  const SpringLaw law{p.epsilon};
  t.V = law.extended_energy(t.g.r, t.sigma);
  t.dV = law.extended_slope(t.g.r, t.sigma);
  t.d2V = law.extended_curvature(t.sigma);
  t.dof_A = {p.dof_x(key.A), p.dof_y(key.A), p.dof_theta(key.A)};
  t.dof_B = {p.dof_x(key.B), p.dof_y(key.B), p.dof_theta(key.B)};
  return t;
}

namespace {

/// Calls f for every term key of the pair images whose centres are close enough to touch.
template <class F>
void for_each_term_key(const Packing& p, const std::vector<PairImage>& pairs, F&& f) {
  for (const PairImage& pi : pairs) {
    const LatticeShift t = pi.shift, mt{-t.m1, -t.m2};
    const double reach = p.reach(pi.i) + p.reach(pi.j);
    const Eigen::Vector2d d = p.centre(pi.j) - p.centre(pi.i) + p.box.shift(t.m1, t.m2);
    if (d.squaredNorm() >= reach * reach) continue;
    if (p.shape == Shape::disk) {
      f(TermKey{pi.i, pi.j, 0, t});
      continue;
    }
    for (int a : {1, -1}) f(TermKey{pi.i, pi.j, a, t});
    for (int a : {1, -1}) f(TermKey{pi.j, pi.i, a, mt});
  }
}

}  // namespace

std::vector<Term> candidate_terms(const Packing& p, const std::vector<PairImage>& pairs,
                                  bool hessian) {
  std::vector<Term> out;
  out.reserve(pairs.size() * 4);
  for_each_term_key(p, pairs, [&](const TermKey& k) {
    out.push_back(evaluate_term(p, k, Projection::automatic, 0, hessian));
  });
  return out;
}

std::vector<Term> active_terms(const Packing& p, const std::vector<PairImage>& pairs, bool hessian) {
  std::vector<Term> out;
  for_each_term_key(p, pairs, [&](const TermKey& k) {
    Term t = evaluate_term(p, k, Projection::automatic, 0, false);
    if (!SpringLaw::is_active(t.g.r, t.sigma)) return;
    out.push_back(hessian ? evaluate_term(p, k, Projection::automatic, 0, true) : t);
  });
  return out;
}

std::vector<Term> frozen_terms(const Packing& p, const std::vector<TermState>& network, bool hessian) {
  std::vector<Term> out;
  out.reserve(network.size());
  for (const TermState& s : network) {
    out.push_back(evaluate_term(p, s.key, s.interior ? Projection::interior : Projection::clamped,
                                s.end, hessian));
  }
  return out;
}

}  // namespace phigamma
