// Contact terms of the endpoint-sum model: which terms exist, and their geometry and spring values.
#pragma once

#include <array>
#include <compare>
#include <vector>

#include <Eigen/Core>

#include "geometry/focus_segment.hpp"
#include "geometry/pair_images.hpp"
#include "model/packing.hpp"
#include "model/spring_law.hpp"

namespace phigamma {

/// Identity of one term T(A, B, a) (MODEL.md section 4): the focus a = +/-1 of particle B against
/// the segment of particle A, through the image d = r_B - r_A + shift. Disks: one term per pair
/// image with a = 0. Keys are comparable, so sets of keys are canonical contact networks.
struct TermKey {
  int A = 0;
  int B = 0;
  int a = 0;
  LatticeShift shift;
  friend bool operator==(const TermKey&, const TermKey&) = default;
  friend auto operator<=>(const TermKey&, const TermKey&) = default;
};

/// A term together with the projection state a network holds it in: interior ("end-middle") or
/// clamped at end `end` of A ("end-end"). Disks are always clamped with end +1 (l = 0).
struct TermState {
  TermKey key;
  bool interior = false;
  int end = 1;
  friend bool operator==(const TermState&, const TermState&) = default;
  friend auto operator<=>(const TermState&, const TermState&) = default;
};

/// An evaluated term: geometry, spring values and the global degrees of freedom it touches.
struct Term {
  TermKey key;
  double sigma = 0;       ///< sigma_AB [sigma_s]
  Eigen::Vector2d d;      ///< r_B - r_A, imaged
  double theta_A = 0, theta_B = 0;
  Eigen::Vector2d u_A, u_B;  ///< unit axes (cos theta, sin theta)
  FocusSegment g;         ///< r, n, s, interior, dr/dzeta, d2r/dzeta2
  double V = 0, dV = 0, d2V = 0;  ///< V(r), V'(r), V''(r)
  std::array<int, 3> dof_A{-1, -1, -1};  ///< indices of x_A, y_A, theta_A in q (-1: none)
  std::array<int, 3> dof_B{-1, -1, -1};
  TermState state() const { return {key, g.interior, g.interior ? 0 : g.end}; }
};

/// Every term of the candidate pair images whose centres are within reach + skin, with the
/// automatic projection and its true distance, whether or not it is in contact (used to watch
/// for contacts closing; pass the skin the pairs were searched with).
std::vector<Term> candidate_terms(const Packing& p, const std::vector<PairImage>& pairs,
                                  bool hessian, double skin = 0.0);
/// The active terms (r < sigma_AB) of the candidate pair images: the true energy is their sum.
std::vector<Term> active_terms(const Packing& p, const std::vector<PairImage>& pairs, bool hessian);
/// The same into `out` (its storage is reused: minimisers call this at every step).
void active_terms(const Packing& p, const std::vector<PairImage>& pairs, bool hessian, std::vector<Term>& out);
/// The terms of a frozen network, each held in its projection state and continued past r = sigma
/// with the extended spring: a smooth energy that equals the true one while the network is valid.
std::vector<Term> frozen_terms(const Packing& p, const std::vector<TermState>& network, bool hessian);
/// The same into `out` (its storage is reused: no allocation once it has held as many terms).
void frozen_terms(const Packing& p, const std::vector<TermState>& network, bool hessian, std::vector<Term>& out);
/// Evaluate one term of p in a given projection mode (automatic, or frozen as in `state`).
Term evaluate_term(const Packing& p, const TermKey& key, Projection mode, int end, bool hessian);
/// The same with the unit axes of all particles precomputed (axes[i] = (cos theta_i, sin theta_i),
/// (1, 0) for disks).
Term evaluate_term(const Packing& p, const std::vector<Eigen::Vector2d>& axes, const TermKey& key,
                   Projection mode, int end, bool hessian);
/// The same into t (its storage is reused).
void evaluate_term(const Packing& p, const std::vector<Eigen::Vector2d>& axes, const TermKey& key, Projection mode,
                   int end, bool hessian, Term& t);

}  // namespace phigamma
