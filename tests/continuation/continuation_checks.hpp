// Acceptance checks of the continuation engine (issue 4), shared by the default and slow tests of
// src/continuation: G1 + G2 + G3 = G, force balance and P = P_t along pressure paths, event
// location and point / jump classification, and the stress-dilatancy relation.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <optional>
#include <tuple>
#include <string>
#include <utility>
#include <ostream>
#include <vector>

#include "continuation/engine.hpp"
#include "continuation/frozen_network.hpp"
#include "continuation/test_functions.hpp"
#include "model/affine.hpp"
#include "model/contact_network.hpp"
#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "protocols/compression.hpp"
#include "support/jammed_packings.hpp"

namespace phigamma::test {

// ---------------------------------------------------------------------------------------------
// Running paths
// ---------------------------------------------------------------------------------------------

/// The jammed packing a path starts from: jammed(N, R, P, seed) of tests/support.
struct PathCase {
  int N = 6;
  double R = 1.0;
  double P = 1e-4;
  std::uint64_t seed = 1;
};

/// A parametrised case over several seeds (N, R, P and the seeds), named "N16_R150_P1em04".
struct SeedsCase {
  int N;
  double R;
  double P;
  std::vector<std::uint64_t> seeds;
};

inline void PrintTo(const SeedsCase& c, std::ostream* os) { *os << case_label(c.N, c.R, c.P); }

inline std::string seeds_case_label(const ::testing::TestParamInfo<SeedsCase>& info) {
  return case_label(info.param.N, info.param.R, info.param.P);
}

inline std::string seed_label(const PathCase& c) {
  return case_label(c.N, c.R, c.P) + "_seed" + std::to_string(c.seed);
}

inline EngineOptions path_options(PathKind kind, double P, double tau_end, std::vector<double> sample_at,
                                  SampleDetail detail) {
  EngineOptions o;
  o.kind = kind;
  o.P_target = P;
  o.tau_end = tau_end;
  o.sample_at = std::move(sample_at);
  o.detail = detail;
  return o;
}

/// How many seeds gave a usable path. A seed whose path does not complete may be skipped only if
/// most seeds (more than half) complete; the count is printed and asserted by the caller.
struct SeedTally {
  int run = 0, completed = 0;
  void add(const PathResult& r, const std::string& label) {
    ++run;
    if (r.completed) {
      ++completed;
    } else {
      std::printf("[ measured ] %s: path NOT completed (%s) after %zu families, %zu events\n",
                  label.c_str(), r.message.c_str(), r.families.size(), r.events.size());
    }
  }
  /// A seed whose start packing could not be made (the compression protocol's FIRE stalled): no
  /// path, counted as not completed.
  void no_start(const CompressionResult& j, const std::string& label) {
    ++run;
    std::printf("[ measured ] %s: NO start packing (%s)\n", label.c_str(), j.message.c_str());
  }
  void expect_most(const std::string& label) const {
    std::printf("[ measured ] %s: %d of %d paths completed\n", label.c_str(), completed, run);
    EXPECT_GT(2 * completed, run) << label << ": only " << completed << " of " << run
                                  << " paths completed";
  }
};

// ---------------------------------------------------------------------------------------------
// Consistency of the records
// ---------------------------------------------------------------------------------------------

/// Families follow each other along the path, each sample lies inside its family's parameter range,
/// and events link the families they separate.
inline void check_records(const PathResult& r, PathKind kind, const std::string& label) {
  const double dir = r.families.size() > 0 && r.families.back().tau_end < r.families.front().tau_start ? -1 : 1;
  for (size_t k = 0; k < r.families.size(); ++k) {
    const FamilyRecord& f = r.families[k];
    EXPECT_EQ(f.id, static_cast<int>(k)) << label;
    EXPECT_GE(dir * (f.tau_end - f.tau_start), 0.0) << label << " family " << k;
    if (k > 0) {
      EXPECT_GE(dir * (f.tau_start - r.families[k - 1].tau_end), 0.0)
          << label << " family " << k << " starts before the previous one ends";
    }
    for (const Sample& s : f.samples) {
      const double tau = kind == PathKind::gamma ? s.phi : s.gamma;
      EXPECT_GE(dir * (tau - f.tau_start), -1e-14)
          << label << " family " << k << " [" << f.tau_start << ", " << f.tau_end << "] has a sample at " << tau;
      EXPECT_LE(dir * (tau - f.tau_end), 1e-14)
          << label << " family " << k << " [" << f.tau_start << ", " << f.tau_end << "] has a sample at " << tau;
    }
  }
  for (size_t k = 0; k < r.events.size(); ++k) {
    const EventRecord& e = r.events[k];
    ASSERT_GE(e.family_before, 0) << label << " event " << k;
    ASSERT_LT(e.family_before, static_cast<int>(r.families.size())) << label << " event " << k;
    EXPECT_EQ(r.families[e.family_before].end_event, static_cast<int>(k)) << label << " event " << k;
    if (e.family_after >= 0) {
      EXPECT_EQ(r.families[e.family_after].start_event, static_cast<int>(k)) << label << " event " << k;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Acceptance 1: G1 + G2 + G3 = G (paper Eq. 7, MODEL.md section 10)
// ---------------------------------------------------------------------------------------------

// The stencils of stress_dilatancy.hpp are Richardson-combined central differences of phi and U
// on fixed-P curves, documented to ~1e-7; the acceptance asks for 1e-4. Their error is a fraction
// of the terms being summed, not of their sum: G passes through zero inside some families of these
// small packings (MODEL.md 8) while G2 and G3 stay finite and cancel (N = 16, R = 1.5, P = 1e-4,
// seed 2: G = -2.0e-7 from G2 = -6.49e-4 and G3 = 6.42e-4). The comparison is therefore relative to
// max(|G|, |G1|, |G2|, |G3|), which is |G| whenever G is not such a cancellation.
constexpr double kTolDecomposition = 1e-4;
// At the end of a family that ends in an instability (a fold of the fixed-P curve phi_P(gamma))
// the stencil gamma +/- {h, 2h} (h = 3e-5) reaches past the fold, where the family has no state:
// G1..G3 are NaN there by design. Samples closer than this to such an end are counted, not checked.
constexpr double kFoldMargin = 1e-4;

struct DecompositionStats {
  int samples = 0, at_folds = 0;
  double max_rel = 0;        ///< max |G1 + G2 + G3 - G| / max(|G|, |G1|, |G2|, |G3|)
  double max_rel_G = 0;      ///< max |G1 + G2 + G3 - G| / |G|
  double min_G3_over_scale = std::numeric_limits<double>::infinity();
};

/// Every sample of a pressure path run with SampleDetail::decomposition.
inline void check_decomposition(const PathResult& r, const std::string& label, DecompositionStats& st) {
  double max_rel = 0, max_rel_G = 0, max_G1 = 0, max_G2 = 0;
  int n = 0, at_folds = 0;
  for (const FamilyRecord& f : r.families) {
    const bool ends_in_fold = f.end_event >= 0 && r.events[f.end_event].kind == EventKind::instability;
    for (const Sample& s : f.samples) {
      if (ends_in_fold && std::abs(s.gamma - f.tau_end) < kFoldMargin) {
        ++at_folds;
        continue;
      }
      ++n;
      // Each term is reported on its own, and none is NaN (a failed stencil leaves NaN).
      EXPECT_TRUE(std::isfinite(s.G) && std::isfinite(s.G1) && std::isfinite(s.G2) && std::isfinite(s.G3))
          << label << " family " << f.id << " (tau " << f.tau_start << " to " << f.tau_end << ") gamma "
          << s.gamma << ": G " << s.G << " G1 " << s.G1 << " G2 " << s.G2 << " G3 " << s.G3;
      if (!std::isfinite(s.G1 + s.G2 + s.G3 + s.G)) continue;
      const double scale = std::max({std::abs(s.G), std::abs(s.G1), std::abs(s.G2), std::abs(s.G3)});
      const double err = std::abs(s.G1 + s.G2 + s.G3 - s.G);
      max_rel = std::max(max_rel, err / scale);
      max_rel_G = std::max(max_rel_G, err / std::abs(s.G));
      max_G1 = std::max(max_G1, std::abs(s.G1) / scale);
      max_G2 = std::max(max_G2, std::abs(s.G2) / scale);
      EXPECT_LT(err / scale, kTolDecomposition)
          << label << " family " << f.id << " gamma " << s.gamma << ": G " << s.G << " G1 + G2 + G3 "
          << s.G1 + s.G2 + s.G3 << " (" << s.G1 << ", " << s.G2 << ", " << s.G3 << ")";
      // G3 = -(1/phi)(dP/dgamma)_phi (dphi/dgamma)_P = (B/phi^2)(dphi/dgamma)_P^2 with
      // (dphi/dgamma)_P = -(dP/dgamma)_phi/(dP/dphi)_gamma and B = phi (dP/dphi)_gamma. A state
      // that is stable on a pressure path (enthalpy Hessian positive, Sample::min_eigenvalue > 0)
      // has B > 0, so G3 >= 0; the allowance is the stencil's error on the terms.
      EXPECT_GT(s.min_eigenvalue, 0.0) << label << " family " << f.id << " gamma " << s.gamma;
      EXPECT_GE(s.G3, -1e-8 * scale) << label << " family " << f.id << " gamma " << s.gamma;
      st.min_G3_over_scale = std::min(st.min_G3_over_scale, s.G3 / scale);
    }
  }
  st.samples += n;
  st.at_folds += at_folds;
  st.max_rel = std::max(st.max_rel, max_rel);
  st.max_rel_G = std::max(st.max_rel_G, max_rel_G);
  std::printf("[ measured ] decomposition %s: %zu families, %d samples (+%d at folds), max |G1+G2+G3-G| / "
              "scale %.2e, / |G| %.2e; max |G1|/scale %.2e, max |G2|/scale %.2e\n",
              label.c_str(), r.families.size(), n, at_folds, max_rel, max_rel_G, max_G1, max_G2);
}

// ---------------------------------------------------------------------------------------------
// Acceptance 2: force balance and P = P_t along pressure paths
// ---------------------------------------------------------------------------------------------

// The corrector accepts |P - P_t| < 1e-10 P_t + 2e-15: P carries an absolute round-off of
// ~1e-16 sigma_s per overlap (overlaps are ~P sigma_s while the distances are ~1 sigma_s), so the
// relative precision floor of P is ~1e-16 / P. 1e-10 relative is reachable for P_t >= 1e-4; at
// P_t = 1e-5 states of N = 16 packings reach 2.9e-10 (2.9e-15 absolute, the corrector's floor),
// and at P_t = 1e-7 the floor is ~1e-9 relative, which is why acceptance 2 is checked at
// P_t >= 1e-5 with the tolerance below: 1e-10, or the corrector's floor where that is larger.
constexpr double kTolPressure = 1e-10;
inline double tol_pressure(double P_t) { return std::max(kTolPressure, (1e-10 * P_t + 3e-15) / P_t); }
constexpr double kTolForce = 1e-12;

struct BalanceStats {
  int states = 0, samples = 0;
  double max_residual = 0, max_dP_state = 0, max_dP_sample = 0;
};

/// Every sample of a path run with EngineOptions::keep_sample_states (Sample::P and the stored
/// state evaluated afresh: automatic pair search, true active terms), and the other stored states
/// (FamilyRecord::first_state, EventRecord::before / after, PathResult::final_state).
inline void check_pressure_balance(const PathResult& r, double P_t, const std::string& label, BalanceStats& st) {
  double max_res = 0, max_dPs = 0, max_dP = 0;
  int n_states = 0, n_samples = 0;
  auto state = [&](const Packing& p, const std::string& what) {
    ++n_states;
    const double res = max_residual(p);
    const double dP = std::abs(pressure_of(p) - P_t) / P_t;
    max_res = std::max(max_res, res);
    max_dPs = std::max(max_dPs, dP);
    EXPECT_LT(res, kTolForce) << label << " " << what << ": max |dU/dq| " << res;
    EXPECT_LT(dP, tol_pressure(P_t)) << label << " " << what << ": P " << pressure_of(p);
  };
  for (const FamilyRecord& f : r.families) {
    state(f.first_state, "first state of family " + std::to_string(f.id));
    ASSERT_EQ(f.sample_states.size(), f.samples.size()) << label << " family " << f.id;
    for (size_t k = 0; k < f.samples.size(); ++k) {
      const Sample& s = f.samples[k];
      ++n_samples;
      const double dP = std::abs(s.P - P_t) / P_t;
      max_dP = std::max(max_dP, dP);
      EXPECT_LT(dP, tol_pressure(P_t)) << label << " family " << f.id << " gamma " << s.gamma << ": P " << s.P;
      EXPECT_EQ(f.sample_states[k].box.gamma, s.gamma) << label << " family " << f.id;
      state(f.sample_states[k], "sample at gamma " + std::to_string(s.gamma) + " of family " + std::to_string(f.id));
    }
  }
  for (size_t k = 0; k < r.events.size(); ++k) {
    state(r.events[k].before, "before event " + std::to_string(k));
    state(r.events[k].after, "after event " + std::to_string(k));
  }
  state(r.final_state, "final state");
  st.states += n_states;
  st.samples += n_samples;
  st.max_residual = std::max(st.max_residual, max_res);
  st.max_dP_state = std::max(st.max_dP_state, max_dPs);
  st.max_dP_sample = std::max(st.max_dP_sample, max_dP);
  std::printf("[ measured ] balance %s: %d states (%d samples) max |dU/dq| %.1e max |P-P_t|/P_t %.1e | "
              "Sample::P max |P-P_t|/P_t %.1e\n",
              label.c_str(), n_states, n_samples, max_res, max_dPs, max_dP);
}

// ---------------------------------------------------------------------------------------------
// Acceptance 3: events located to 1e-10 in the path parameter; point and jump changes
// ---------------------------------------------------------------------------------------------

constexpr double kTolLocate = 1e-10;  ///< in tau (gamma for pressure and phi paths)
/// A test function (a distance or a projection, ~1-4 sigma_s) is known to a few ulp, ~1e-15 sigma_s,
/// so no root finder can place the root of one moving at |df/dtau| closer than 1e-15 / |df/dtau|:
/// the location window is kTolLocate + kTestFunctionRoundoff / |rate|.
constexpr double kTestFunctionRoundoff = 1e-15;
/// The terms a point change adds, removes or retypes are at their boundary (r = sigma_AB or
/// |s*| = l_A) to 1e-9 sigma_s: ten times what they move in 1e-10 of tau at rates ~1-10.
constexpr double kTolBoundary = 1e-9;

/// The terms of a canonical network (FamilyRecord::network, EventRecord::added / removed / retyped)
/// with the image shifts of the stored, possibly unwrapped, coordinates of `at`. A canonical gauge
/// changes the shift of every term of a pair (A, B) by one integer offset o_B - o_A (MODEL.md 2;
/// contact_network.hpp), so the raw shifts are found from the geometry, independently of how the
/// gauge is fixed: for each pair, the offset that maps its canonical terms onto images of the pair
/// within kMatchSkin of touching at `at` (r - sigma_AB < 1e-6 sigma_s: images of one pair are a box
/// length apart, so the match is unambiguous). `ok` is false if some pair has no such offset. How
/// closely each term touches is for the caller to check (term_gap), at the precision the event
/// location gives it: a term that closes at rate |dr/dtau| is kTolLocate |dr/dtau| from touching.
struct RawNetwork {
  Network network;
  bool ok = true;
};
constexpr double kMatchSkin = 1e-6;

/// r - sigma_AB of a term at p, in its automatic projection (< 0: overlapping).
inline double term_gap(const Packing& p, const TermKey& key) {
  const Term t = evaluate_term(p, key, Projection::automatic, 0, false);
  return t.g.r - t.sigma;
}

inline RawNetwork raw_network(const Network& canonical, const Packing& at) {
  std::map<std::tuple<int, int, int>, std::vector<LatticeShift>> touching;
  for (const Term& t : candidate_terms(at, find_pair_images(at, kMatchSkin, PairSearch::automatic), false, kMatchSkin)) {
    if (t.g.r - t.sigma < kMatchSkin) touching[{t.key.A, t.key.B, t.key.a}].push_back(t.key.shift);
  }
  // Offsets delta = o_B - o_A (for A < B; the term B>A of the same image carries -delta) per pair.
  std::map<std::pair<int, int>, std::vector<Eigen::Vector2i>> offsets;
  std::map<std::pair<int, int>, bool> started;
  for (const TermState& s : canonical.terms) {
    const int lo = std::min(s.key.A, s.key.B), hi = std::max(s.key.A, s.key.B);
    const int sign = s.key.A <= s.key.B ? 1 : -1;
    std::vector<Eigen::Vector2i> cand;
    if (lo == hi) {
      cand.push_back(Eigen::Vector2i::Zero());  // self-images: o_A - o_A = 0
    } else {
      for (const LatticeShift& m : touching[{s.key.A, s.key.B, s.key.a}]) {
        cand.push_back(sign * Eigen::Vector2i(s.key.shift.m1 - m.m1, s.key.shift.m2 - m.m2));
      }
    }
    auto& have = offsets[{lo, hi}];
    if (!started[{lo, hi}]) {
      have = cand;
      started[{lo, hi}] = true;
    } else {
      std::vector<Eigen::Vector2i> both;
      for (const auto& d : have) {
        if (std::find(cand.begin(), cand.end(), d) != cand.end()) both.push_back(d);
      }
      have = both;
    }
  }
  RawNetwork out;
  for (TermState s : canonical.terms) {
    const int lo = std::min(s.key.A, s.key.B), hi = std::max(s.key.A, s.key.B);
    const int sign = s.key.A <= s.key.B ? 1 : -1;
    const auto& have = offsets[{lo, hi}];
    if (have.empty()) {
      out.ok = false;
      continue;
    }
    s.key.shift.m1 -= sign * have.front().x();
    s.key.shift.m2 -= sign * have.front().y();
    out.network.terms.push_back(s);
  }
  std::sort(out.network.terms.begin(), out.network.terms.end());
  return out;
}

/// The frozen family of a network in a state of it, its rattlers and sliders found afresh: a
/// recorded family rebuilt from its first state.
inline FrozenNetwork frozen_family(const Packing& state, const Network& net) {
  return FrozenNetwork(state, net, find_floppy_particles(state, frozen_terms(state, net.terms, true)));
}

/// A state of the frozen family `fam` at tau_before + dtau, reached from `before` like the engine
/// does (tangent predictor, Newton corrector); nullopt where the corrector finds no state.
inline std::optional<Packing> family_state_at(const FrozenNetwork& fam, const Packing& before, PathKind kind,
                                              double P_t, double dtau) {
  auto step = [&](const Packing& from, double h) -> std::optional<Packing> {
    Packing p = from;
    const FrozenEvaluation e = fam.evaluate(p);
    const Tangent t = fam.tangent(p, kind, e);
    FrozenNetwork::predict(p, kind, t, h);
    if (kind == PathKind::gamma) {
      scale_to_phi(p, path_parameter(from, kind) + h);
    } else {
      p.box.gamma = from.box.gamma + h;
    }
    if (!fam.correct(p, kind, P_t).converged) return std::nullopt;
    return p;
  };
  if (std::optional<Packing> p = step(before, dtau)) return p;
  // Next to a fold the tangent diverges (~1/lambda_min) and one predictor step of dtau leaves the
  // corrector's basin: walk there in steps growing from dtau / 2^20, each predicted afresh.
  Packing cur = before;
  double done = 0, h = dtau / (1 << 20);
  while (std::abs(done) < std::abs(dtau)) {
    if (std::abs(done + h) > std::abs(dtau)) h = dtau - done;
    std::optional<Packing> p = step(cur, h);
    if (!p) return std::nullopt;
    cur = *p;
    done += h;
    h *= 2;
  }
  return cur;
}

/// The state of the frozen family `fam` at tau_target, walked to from `from` (a state of the family)
/// on its stable branch towards a fold at tau_fold: each step covers at most half the distance to
/// the fold, so the predictor stays in the corrector's basin as the tangent diverges. nullopt if
/// the corrector fails or the smallest eigenvalue does not stay positive.
inline std::optional<Packing> walk_to_fold(const FrozenNetwork& fam, const Packing& from, PathKind kind, double P_t,
                                           double tau_target, double tau_fold) {
  Packing cur = from;
  double tau = path_parameter(cur, kind);
  const double dir = tau_target >= tau ? 1.0 : -1.0;
  for (int k = 0; k < 200 && dir * (tau_target - tau) > 0; ++k) {
    const double h = dir * std::min(dir * (tau_target - tau), 0.5 * std::abs(tau_fold - tau));
    std::optional<Packing> p = family_state_at(fam, cur, kind, P_t, h);
    if (!p || !(fam.stability(*p, kind, fam.evaluate(*p)) > 0)) return std::nullopt;
    cur = std::move(*p);
    tau = path_parameter(cur, kind);
  }
  return cur;
}

/// Groups of check_events (each a separate test, so that a failure names what fails).
enum EventChecks : unsigned {
  check_balance = 1,         ///< fresh force balance before and after
  check_location = 2,        ///< the bracket of the triggering test function
  check_classification = 4,  ///< point changes continuous at boundary terms, jumps relax
};

struct EventStats {
  int point = 0, jump = 0, instability = 0, unmatched = 0, bracketed = 0;
  int caged = 0;               ///< rattlers caged (located by their contacts touching)
  int slider_ends = 0;         ///< instabilities flagged slider_loaded (checked by the axial force)
  double max_distance = 0;     ///< max estimated |tau* - tau_before|
  double max_boundary = 0;     ///< max margin of a changed term at a point change
  double max_dU_point = 0;     ///< max |dU| / U at point changes
  double max_dSigma_point = 0; ///< max |dSigma| / G_affine at point changes
  double min_dG_point = std::numeric_limits<double>::infinity();  ///< min |dG| / G_affine
  /// Type changes whose contact the relaxed shear barely slides: G jumps by less than 1e-9 G_a,
  /// explained by the sliding bound of check_events.
  int slow_sliding = 0;
  double max_slow_sliding_dG = 0;  ///< their max |dG| / G_affine
  double max_residual = 0;     ///< fresh max |dU/dq| at event states
  double max_jump_excess = -std::numeric_limits<double>::infinity();  ///< see check_events
  double max_jump_dU_error = 0;  ///< max |dU - (U of the new family at the event - U before)| / tolerance
  int new_family_unreached = 0;  ///< jumps whose new family has no state at the event's tau
  unsigned checks = check_balance | check_location | check_classification;  ///< applied
  void print(const std::string& label) const {
    std::printf("[ measured ] events %s: %d point, %d jump (%d instabilities)", label.c_str(), point, jump,
                instability);
    if (checks & check_location) {
      std::printf(" | location: %d bracketed to %.0e, %d caged rattlers, %d slider ends, %d unmatched, max distance "
                  "to root %.1e",
                  bracketed, kTolLocate, caged, slider_ends, unmatched, max_distance);
    }
    if (checks & check_classification) {
      std::printf(" | point: max boundary margin %.1e, max |dU|/U %.1e, max |dSigma|/G_a %.1e, min |dG|/G_a "
                  "%.1e | jump: max change/U %.2e, max dU error/tolerance %.1e (%d without the new family at tau)",
                  max_boundary, max_dU_point, max_dSigma_point, min_dG_point, max_jump_excess, max_jump_dU_error,
                  new_family_unreached);
      if (slow_sliding > 0) {
        std::printf(" | %d type changes with slow sliding (max |dG|/G_a %.1e, explained)", slow_sliding,
                    max_slow_sliding_dG);
      }
    }
    if (checks & check_balance) std::printf(" | max fresh residual %.1e", max_residual);
    std::printf("\n");
  }
};

/// Every event of a path:
///  - the state before the event is a state of the old family (its network rebuilt from the
///    records reproduces U of the family's last sample) and is force balanced afresh, as is the
///    state after (a contact the engine missed shows up here);
///  - the test function that triggered the event (of the changed terms for point changes, the one
///    of the event's kind closest to its root otherwise, the smallest eigenvalue for instabilities)
///    is positive on the old family a window (kTolLocate = 1e-10, see kTestFunctionRoundoff) before
///    the event and negative, or the family has no state, a window after it: the event is located
///    to 1e-10 in tau;
///  - a point change changes only terms that are at their boundary (kTolBoundary) and is
///    continuous: |dU| < 1e-10 U and |dSigma| < 1e-10 G_affine (the stress carried by a term at zero
///    overlap, or the C1 change at a clamp boundary, vanishes), while G jumps: |dG| > 1e-9 G_affine,
///    far above the round-off of G (~1e-13 G_affine);
///  - a jump change changes U. The engine relaxes from the old state carried affinely jump_offset
///    past the event, and the relaxation lowers what the path holds fixed there: U at fixed phi or
///    gamma, the enthalpy U + P_t A at fixed P ("change", over U, must be < 1e-12). The engine's
///    dU is the discontinuity at the event: U of the new family solved back at the event's tau,
///    minus U before (to jump_dU_tolerance). That can be > 0 by up to offset x the jump of dU/dtau:
///    a fold relaxed 1e-6 past it can land on a branch that lies just above at the event itself.
/// The engine brings the new state back along its tangent, exact to O(delta^2 d2U/dtau2) with
/// d2U/dtau2 ~ A x (a modulus) (delta = jump_offset = 1e-6): jump_dU_tolerance is that with ten
/// times G_affine for the modulus, plus round-off. Without the correction dU also holds the
/// path's work over delta, |Sigma| A delta or P A delta / phi, some 1e6 times more.
inline double jump_dU_tolerance(double A, double G_affine, double U) {
  const double delta = EngineOptions{}.jump_offset;
  return 10 * A * std::abs(G_affine) * delta * delta + 1e-12 * U;
}

inline void check_events(const PathResult& r, PathKind kind, double P_t, const std::string& label, EventStats& st,
                         unsigned checks = check_balance | check_location | check_classification) {
  EventStats local;
  local.checks = st.checks = checks;
  for (size_t k = 0; k < r.events.size(); ++k) {
    const EventRecord& ev = r.events[k];
    const std::string where = label + " event " + std::to_string(k) + " (" + to_string(ev.kind) +
                              (ev.point ? ", point" : ", jump") + ", tau " + std::to_string(ev.tau) + ")";
    ASSERT_GE(ev.family_before, 0) << where;
    const FamilyRecord& fb = r.families[ev.family_before];
    ASSERT_FALSE(fb.samples.empty()) << where;
    const Sample& s_before = fb.samples.back();  // the family ends at the event: its end sample
    // Rebuild the old family in the gauge of the engine's coordinates.
    const RawNetwork raw = raw_network(fb.network, fb.first_state);
    ASSERT_TRUE(raw.ok) << where << ": a term of the family's network does not touch in its first state (see the event that began the family)";
    const Network& net = raw.network;
    ASSERT_TRUE(canonical_network(net, fb.first_state) == fb.network) << where;
    const FrozenNetwork fam = frozen_family(fb.first_state, net);
    {
      // Every term touches in the family's first state (r - sigma_AB < kTolBoundary), except the
      // terms the event that began the family added: those are checked at that event, to what its
      // location allows at the rate they closed with in the family before it (kTolLocate |rate|;
      // a point change into a barely stable network can close a 3e-3 gap in 2e-8 of gamma).
      std::set<TermKey> added_at_start;
      if (fb.start_event >= 0) {
        for (const TermState& s : raw_network(Network{r.events[fb.start_event].added}, fb.first_state).network.terms) {
          added_at_start.insert(s.key);
        }
      }
      for (const TermState& s : net.terms) {
        if (added_at_start.count(s.key)) continue;
        EXPECT_LT(term_gap(fb.first_state, s.key), kTolBoundary)
            << where << ": term " << s.key.A << ">" << s.key.B << ":" << s.key.a
            << " of the family's network does not touch in its first state (see the event that began the family)";
      }
    }
    const Packing& before = ev.before;
    const FrozenEvaluation e = fam.evaluate(before);
    ASSERT_NEAR(e.U, s_before.U, 1e-12 * s_before.U) << where << ": the rebuilt family is not the old one";
    // Fresh force balance on both sides (a missed contact shows up here).
    if (checks & check_balance) {
      const double res_b = max_residual(before);
      local.max_residual = std::max(local.max_residual, res_b);
      EXPECT_LT(res_b, kTolForce) << where << ": state before the event is not force balanced";
      if (r.unjammed && ev.family_after < 0) {
        // The jump that ends the path in an unjammed state: relaxed until U/N < 1e-20
        // (RelaxOptions::unjammed_energy_per_particle), not to a force tolerance.
        const std::vector<Term> ta = active_terms_of(ev.after);
        EXPECT_LT(energy(ta) / ev.after.N(), 1e-19) << where << ": the unjammed state has energy";
      } else {
        const double res_a = max_residual(ev.after);
        local.max_residual = std::max(local.max_residual, res_a);
        EXPECT_LT(res_a, kTolForce) << where << ": state after the event is not force balanced";
      }
    }

    // The triggering test function at `before`.
    const Tangent t = fam.tangent(before, kind, e);
    const std::vector<TestFunction> tests = test_functions(before, fam, e, t);
    std::vector<TermKey> changed;
    if (ev.point) {
      for (const TermState& s : raw_network(Network{ev.kind == EventKind::contact_open    ? ev.removed
                                                    : ev.kind == EventKind::contact_close ? ev.added
                                                                                          : ev.retyped},
                                            before)
                                    .network.terms) {
        changed.push_back(s.key);
      }
    }
    if (ev.point && (checks & check_classification)) {
      // Every term a point change adds, removes or retypes is at its boundary there: within
      // kTolBoundary, or within kTolLocate in tau at its rate (terms that join an event at a root
      // up to 1e-10 away; a type change moves s* at rates ~10).
      auto at_boundary = [&](const std::vector<TermState>& v, bool projection) {
        const RawNetwork changed_raw = raw_network(Network{v}, before);
        EXPECT_TRUE(changed_raw.ok) << where << ": a changed term does not touch at the event";
        for (const TermState& s : changed_raw.network.terms) {
          const Term tm = evaluate_term(before, s.key, Projection::automatic, 0, false);
          const double margin = projection ? std::abs(std::abs(tm.g.s_star) - before.half_length[s.key.A])
                                           : std::abs(tm.g.r - tm.sigma);
          double rate = 0;
          for (const TestFunction& f : tests) {
            if (f.key == s.key && f.has_rate && (f.kind == EventKind::type_change) == projection) {
              rate = std::max(rate, std::abs(f.rate));
            }
          }
          local.max_boundary = std::max(local.max_boundary, margin);
          EXPECT_LT(margin, kTolBoundary + kTolLocate * rate) << where << ": changed term " << s.key.A << ">" << s.key.B << ":"
                                          << s.key.a << (projection ? " has |s*| - l = " : " has r - sigma = ")
                                          << margin << " at the event";
        }
      };
      at_boundary(ev.added, false);
      at_boundary(ev.removed, false);
      at_boundary(ev.retyped, true);
    }
    const TestFunction* trig = nullptr;
    double best = std::numeric_limits<double>::infinity();
    for (const TestFunction& f : tests) {
      if (f.kind != ev.kind) continue;
      if (ev.kind != EventKind::instability && ev.point &&
          std::find(changed.begin(), changed.end(), f.key) == changed.end()) {
        continue;
      }
      const double d = std::abs(f.value) / std::max(std::abs(f.rate), 1e-300);
      if (ev.kind == EventKind::instability || d < best) {
        best = d;
        trig = &f;
      }
    }
    const bool unjamming = r.unjammed && ev.family_after < 0 && !ev.point;
    // Unjamming on a fixed-phi path where every contact opens at once (lambda_min touches zero, a
    // bifurcation: the corrector may continue on another branch past it): located if every
    // contact is within 1e-10 of its root, value / |rate|. An unjamming that follows one contact
    // opening (the new network is unstable and relaxes to an unjammed state) is checked like
    // every other event.
    double all_open = std::numeric_limits<double>::infinity();
    if (unjamming && ev.kind == EventKind::contact_open) {
      all_open = 0;
      for (const TestFunction& f : tests) {
        if (f.kind != EventKind::contact_open || !f.has_rate || f.rate == 0) continue;
        all_open = std::max(all_open, std::abs(f.value) / std::abs(f.rate));
      }
    }
    if (!(checks & check_location)) {
      // location not checked here
    } else if (ev.slider_loaded) {
      // An instability that is no fold (EventRecord::slider_loaded): stable there (lambda_min > 0),
      // and the true energy's force along the axis of one of its sliders is at the corrector's
      // tolerance (1e-12; at a state of a family it is round-off, ~1e-15).
      ASSERT_TRUE(trig) << where;
      EXPECT_GT(trig->value, 0.0) << where << ": lambda_min at a slider's end";
      const std::vector<Term> tb = active_terms_of(before);
      const Eigen::VectorXd g = gradient(tb, before.n_dof());
      double axial = 0;
      for (int i = 0; i < before.N(); ++i) {
        if (!fam.floppy().slider[i]) continue;
        const double th = before.q[before.dof_theta(i)];
        axial = std::max(axial, std::abs(g[before.dof_x(i)] * std::cos(th) + g[before.dof_y(i)] * std::sin(th)));
      }
      EXPECT_GT(axial, 1e-13) << where << ": no slider carries a force along its axis at a slider's end";
      ++local.slider_ends;
    } else if (all_open < kTolLocate) {
      local.max_distance = std::max(local.max_distance, all_open);
      ++local.bracketed;
    } else if (!trig && ev.kind == EventKind::contact_close && !ev.added.empty() &&
               std::all_of(ev.added.begin(), ev.added.end(), [&](const TermState& s) {
                 return fam.floppy().rattler[s.key.A] || fam.floppy().rattler[s.key.B];
               })) {
      // A rattler caged by its neighbours: its contacts are not watched by test functions (the
      // engine bisects on "the rattler still fits its cage"). Located if every new contact touches
      // at the event (r - sigma within kTolBoundary, as at point changes); the fresh force balance
      // above checks that the rattler is not pressed into its cage there.
      const RawNetwork added_raw = raw_network(Network{ev.added}, before);
      EXPECT_TRUE(added_raw.ok) << where << ": a caged rattler's new contact does not touch at the event";
      double worst = 0;
      for (const TermState& s : added_raw.network.terms) worst = std::max(worst, std::abs(term_gap(before, s.key)));
      ++local.caged;
      EXPECT_LT(worst, kTolBoundary) << where << ": a caged rattler's new contact is " << worst << " from touching";
    } else if (!trig) {
      ++local.unmatched;
      ADD_FAILURE() << where << ": no test function of the event's kind for the changed terms";
    } else {
      // The window: 1e-10, widened by what round-off allows for a slowly moving test function.
      const double window = kTolLocate + (trig->has_rate && trig->rate != 0
                                              ? kTestFunctionRoundoff / std::abs(trig->rate)
                                              : 0.0);
      const double dir = r.families.back().tau_end >= r.families.front().tau_start ? 1.0 : -1.0;
      // A fold (saddle-node) is checked from further back: there lambda_min^2 is linear in tau,
      // so lambda at tau - W and at the event give the distance to the fold, which must be below
      // the window. (A state within ~1e-16 of the fold can only be left by tiny steps.)
      const bool fold = ev.kind == EventKind::instability;
      const double back = fold ? 100 * window : window;
      std::optional<Packing> lo;
      if (fold) {
        // Near a fold the family's tangent diverges and a walk back from the event may land on
        // another branch: reach tau - W by following the family again from its first state.
        const PathResult again = follow_path(fb.first_state, path_options(kind, P_t, ev.tau - dir * back, {}, SampleDetail::basic));
        if (again.completed && again.families.back().signature == fb.signature) {
          lo = again.final_state;
        } else {
          // The re-follow left the family before the fold: a rattler's position in its cage
          // depends on the steps that pushed it, so the re-follow can find it caged where the
          // original path did not (the original's state at the fold is force balanced afresh
          // above). The family itself does not depend on its rattlers: walk its frozen network
          // from the last state of it the re-follow reached, towards the fold.
          Packing from = fb.first_state;
          for (std::size_t f = 0; f < again.families.size(); ++f) {
            if (again.families[f].signature != fb.signature) continue;
            const int end = again.families[f].end_event;
            from = end >= 0 ? again.events[end].before : again.final_state;
          }
          lo = walk_to_fold(fam, from, kind, P_t, ev.tau - dir * back, ev.tau);
        }
      } else {
        lo = family_state_at(fam, before, kind, P_t, -dir * back);
      }
      const std::optional<Packing> hi = family_state_at(fam, before, kind, P_t, +dir * window);
      auto value_at = [&](const Packing& p) {
        const FrozenEvaluation ep = fam.evaluate(p);
        return matching_value(*trig, test_functions(p, fam, ep, fam.tangent(p, kind, ep)));
      };
      const double f_lo = lo ? value_at(*lo) : std::numeric_limits<double>::quiet_NaN();
      const double f_hi = hi ? value_at(*hi) : std::numeric_limits<double>::quiet_NaN();
      // Distance to the root: linear in tau for term functions; lambda^2 linear at a fold.
      double distance = std::numeric_limits<double>::quiet_NaN();
      if (fold && lo) {
        distance = trig->value * trig->value * back / std::abs(f_lo * f_lo - trig->value * trig->value);
      } else if (lo && hi) {
        distance = std::abs(trig->value) * 2 * window / std::abs(f_hi - f_lo);
      }
      if (std::isfinite(distance)) local.max_distance = std::max(local.max_distance, distance);
      // Valid a window before the event (at a fold: lambda falls towards the event and its root
      // is within the window), crossed (or no state of the family) a window after it.
      const bool valid_lo = fold ? lo && f_lo > trig->value && trig->value > 0 && distance < window : lo && f_lo > 0;
      const bool crossed_hi = !hi || f_hi < 0;
      if (valid_lo && crossed_hi) ++local.bracketed;
      EXPECT_TRUE(valid_lo) << where << ": test function " << f_lo << " at tau - " << back << " (at tau: "
                            << trig->value << ", rate " << trig->rate << "; estimated distance to the root "
                            << distance << ")";
      EXPECT_TRUE(crossed_hi) << where << ": test function " << f_hi << " at tau + " << window << " (at tau: "
                              << trig->value << ", rate " << trig->rate << "; estimated distance to the root "
                              << distance << ")";
    }

    const double Ga = std::abs(s_before.G_affine);
    if (!(checks & check_classification)) {
      ev.point ? ++local.point : ++local.jump;
      if (!ev.point && ev.kind == EventKind::instability) ++local.instability;
    } else if (ev.point) {
      ++local.point;
      const double dU = std::abs(ev.dU) / e.U, dS = std::abs(ev.dSigma) / Ga, dG = std::abs(ev.dG) / Ga;
      local.max_dU_point = std::max(local.max_dU_point, dU);
      local.max_dSigma_point = std::max(local.max_dSigma_point, dS);
      // On pressure paths the state after is solved afresh at P_t: one ulp of its box size moves U
      // by ~2 P A 1e-16, relative 1e-9 at P_t = 1e-7 (U ~ 2 P^2 A there).
      const double dU_floor = kind == PathKind::pressure ? 1e-15 * ev.P * ev.before.box.area() / e.U : 0.0;
      EXPECT_LT(dU, 1e-10 + dU_floor) << where << ": dU " << ev.dU << " U " << e.U;
      EXPECT_LT(dS, 1e-10) << where << ": dSigma " << ev.dSigma << " G_affine " << Ga;
      if (dG > 1e-9 || ev.kind != EventKind::type_change) {
        local.min_dG_point = std::min(local.min_dG_point, dG);
        EXPECT_GT(dG, 1e-9) << where << ": dG " << ev.dG << " G_affine " << Ga;
      } else {
        // A type change moves only the curvature of its term's distance along the segment: the
        // Hessian changes by a rank-one |V'| / r grad s* grad s*^T, so (Sherman-Morrison on the
        // Schur complement) |dG| ~ |V'| / r (ds*/dgamma)^2 / A with ds*/dgamma the sliding of
        // the contact point under the relaxed shear at fixed phi. Where the relaxed shear barely
        // slides it (one N = 16, R = 2 pair of parallel rods: ds*/dgamma ~ 1e-4 against ~2
        // elsewhere), G jumps by ~1e-14 G_affine. Such a change passes if that bound, from a
        // central difference of s* on the old family, explains the small dG.
        double bound = 0;
        const double h = 1e-7;
        const std::optional<Packing> m = family_state_at(fam, before, PathKind::phi, P_t, -h);
        const std::optional<Packing> p = family_state_at(fam, before, PathKind::phi, P_t, +h);
        ASSERT_TRUE(m && p) << where << ": no fixed-phi states of the old family around the event";
        for (const TermState& s : raw_network(Network{ev.retyped}, before).network.terms) {
          const Term t = evaluate_term(before, s.key, Projection::automatic, 0, false);
          const double ds = (evaluate_term(*p, s.key, Projection::automatic, 0, false).g.s_star -
                             evaluate_term(*m, s.key, Projection::automatic, 0, false).g.s_star) / (2 * h);
          bound += std::abs(t.dV) / t.g.r * ds * ds / (before.box.L * before.box.L);
        }
        ++local.slow_sliding;
        local.max_slow_sliding_dG = std::max(local.max_slow_sliding_dG, dG);
        EXPECT_LT(bound, 1e-8 * Ga) << where << ": dG " << ev.dG << " G_affine " << Ga << ", sliding bound " << bound;
        EXPECT_LT(std::abs(ev.dG), 3 * bound + 1e-13 * Ga)
            << where << ": dG " << ev.dG << " exceeds the sliding bound " << bound;
      }
    } else {
      ++local.jump;
      if (ev.kind == EventKind::instability) ++local.instability;
      EXPECT_GT(std::abs(ev.dU), 1e-10 * e.U) << where << ": a jump change with dU " << ev.dU;
      // The relaxation starts from the old state carried affinely jump_offset past the event and
      // lowers what the path holds fixed there: U at fixed phi or gamma, the enthalpy U + P_t A at
      // fixed P (before the engine's correction of dU, which is checked next).
      const double A = before.box.area();
      const double tau_after = path_parameter(ev.after, kind);
      Packing start = before;
      const double offset = (tau_after > ev.tau ? 1 : -1) * EngineOptions{}.jump_offset;
      if (kind == PathKind::gamma) {
        scale_to_phi(start, ev.tau + offset);
      } else {
        apply_shear(start, offset);
      }
      const double U_start = energy(active_terms_of(start)), U_end = energy(active_terms_of(ev.after));
      const double change = kind == PathKind::pressure ? U_end - U_start + P_t * (ev.after.box.area() - A) : U_end - U_start;
      local.max_jump_excess = std::max(local.max_jump_excess, change / e.U);
      EXPECT_LT(change, 1e-12 * e.U) << where << (kind == PathKind::pressure ? ": enthalpy" : ": energy")
                                     << " rises by " << change << " in the relaxation (U " << e.U << ")";
      // dU is the discontinuity at the event: U of the new family solved back at the event's tau,
      // minus U before.
      if (ev.family_after >= 0) {
        const FamilyRecord& fa = r.families[ev.family_after];
        const RawNetwork raw_a = raw_network(fa.network, fa.first_state);
        ASSERT_TRUE(raw_a.ok) << where << ": a term of the new family does not touch in its first state";
        const FrozenNetwork fam_a = frozen_family(fa.first_state, raw_a.network);
        const double back = ev.tau - path_parameter(fa.first_state, kind);
        if (const std::optional<Packing> at = family_state_at(fam_a, fa.first_state, kind, P_t, back)) {
          const double U_at = fam_a.evaluate(*at).U;
          const double err = std::abs(ev.dU - (U_at - e.U));
          const double tol = jump_dU_tolerance(A, Ga, e.U);
          local.max_jump_dU_error = std::max(local.max_jump_dU_error, err / tol);
          EXPECT_LT(err, tol) << where << ": dU " << ev.dU << ", the new family at the event's tau " << U_at - e.U
                              << " (U " << e.U << ", tolerance " << tol << ")";
        } else {
          ++local.new_family_unreached;
        }
      }
    }
  }
  local.print(label);
  st.point += local.point;
  st.jump += local.jump;
  st.instability += local.instability;
  st.unmatched += local.unmatched;
  st.caged += local.caged;
  st.slider_ends += local.slider_ends;
  st.bracketed += local.bracketed;
  st.max_distance = std::max(st.max_distance, local.max_distance);
  st.max_boundary = std::max(st.max_boundary, local.max_boundary);
  st.max_dU_point = std::max(st.max_dU_point, local.max_dU_point);
  st.max_dSigma_point = std::max(st.max_dSigma_point, local.max_dSigma_point);
  st.min_dG_point = std::min(st.min_dG_point, local.min_dG_point);
  st.slow_sliding += local.slow_sliding;
  st.max_slow_sliding_dG = std::max(st.max_slow_sliding_dG, local.max_slow_sliding_dG);
  st.max_residual = std::max(st.max_residual, local.max_residual);
  st.max_jump_excess = std::max(st.max_jump_excess, local.max_jump_excess);
  st.max_jump_dU_error = std::max(st.max_jump_dU_error, local.max_jump_dU_error);
  st.new_family_unreached += local.new_family_unreached;
}

// ---------------------------------------------------------------------------------------------
// Acceptance 5: Sigma / P = -(1/phi)(dphi/dgamma)_P at low pressure (paper Eqs. 5-6)
// ---------------------------------------------------------------------------------------------

constexpr double kTolDilatancy = 1e-3;
// Sigma / P (the stress ratio, equal to the dilatancy at P -> 0) is typically 0.01-0.3 in these
// small packings and crosses zero inside some families, where a relative comparison measures
// nothing. Below |Sigma / P| = 1e-2 the comparison is absolute, 1e-3 * 1e-2 = 1e-5: still ~100
// times the finite-P correction (1/(A P)) (dU/dgamma)_P ~ P / B ~ 1e-7 at P = 1e-7.
constexpr double kDilatancyFloor = 1e-2;
// Eq. (6) is exact: Sigma / P + (1/phi)(dphi/dgamma)_P = (1/(A P)) (dU/dgamma)_P. Along a family
// that persists as P -> 0, U = O(P^2) and the right side is O(P); but a family whose gamma extent
// is only Delta_gamma ~ 1e2-1e4 P (born at a contact change, gone at the next) varies on that
// scale, and there the right side is ~ c P / Delta_gamma with c ~ 0.02-1 (measured at P = 1e-7:
// 1.1 for Delta_gamma = 5.8e-7, N = 6, R = 2; 3e-3 for 9e-5, N = 6, R = 1.5) - the P -> 0 form is a
// statement about families that survive the limit. It is therefore checked at the samples of
// families longer than kLongFamily = 1e4 P_t, and everywhere through the exact Eq. (6) on the path
// differences; for shorter families the deviation is printed. (Measured: the deviation equals
// (1/(A P))(dU/dgamma)_P of the stencils of stress_dilatancy.hpp to 3 digits.)
constexpr double kLongFamilyOverP = 1e4;
// The exact Eq. (6) from path differences (h = 1e-4, O(h^4)): observed <= 5e-6 of P max(|Sigma/P|,
// floor).
constexpr double kTolDilatancyExact = 1e-4;

struct DilatancyStats {
  int samples = 0, samples_short = 0, stencils = 0, stencils_split = 0;
  double max_rel_lr = 0, max_rel_fd = 0, max_rel_exact = 0;
  double max_dev_short = 0;  ///< max |Sigma/P + (1/phi) dphi/dgamma| in short families
  double max_c_short = 0;    ///< max of that times Delta_gamma / P
};

/// Centres of the finite-difference stencils of check_dilatancy and the sample points they need.
inline std::vector<double> dilatancy_stencil_points(const std::vector<double>& centres, double h) {
  std::vector<double> out;
  for (double c : centres)
    for (int k = -2; k <= 2; ++k) out.push_back(c + k * h);
  return out;
}

inline const Sample* find_sample(const FamilyRecord& f, double gamma) {
  for (const Sample& s : f.samples) {
    if (std::abs(s.gamma - gamma) < 1e-13) return &s;
  }
  return nullptr;
}

/// Along a pressure path at P_t:
///  (a) at every sample, Sigma / P against -(1/phi)(dphi/dgamma)_P from the linear response
///      (Sample::dphi_dgamma_P = -(dP/dgamma)_phi / (dP/dphi)_gamma), if `low_pressure`;
///  (b) at each stencil centre c whose five samples c + {-2..2} h lie in one family, the same with
///      (dphi/dgamma)_P from the path itself (Richardson-combined central differences of phi) if
///      `low_pressure`, and always the exact finite-P relation, paper Eq. (6):
///      Sigma = (1/A)(dU/dgamma)_P - (P/phi)(dphi/dgamma)_P, compared relative to P max(|Sigma/P|, floor).
inline void check_dilatancy(const PathResult& r, double P_t, const std::vector<double>& centres, double h,
                            bool low_pressure, const std::string& label, DilatancyStats& st) {
  auto rel = [](double lhs, double rhs) { return std::abs(lhs - rhs) / std::max(std::abs(lhs), kDilatancyFloor); };
  double max_lr = 0, max_fd = 0, max_ex = 0;
  int n = 0, used = 0, split = 0;
  double max_dev_short = 0, max_c_short = 0;
  int n_short = 0;
  if (low_pressure) {
    for (const FamilyRecord& f : r.families) {
      const double extent = std::abs(f.tau_end - f.tau_start);
      for (const Sample& s : f.samples) {
        const double lhs = s.Sigma / s.P, rhs = -s.dphi_dgamma_P / s.phi;
        const double e = rel(lhs, rhs);
        if (extent < kLongFamilyOverP * P_t) {
          ++n_short;
          max_dev_short = std::max(max_dev_short, std::abs(lhs - rhs));
          max_c_short = std::max(max_c_short, std::abs(lhs - rhs) * extent / P_t);
          continue;
        }
        ++n;
        max_lr = std::max(max_lr, e);
        EXPECT_LT(e, kTolDilatancy) << label << " family " << f.id << " (tau " << f.tau_start << " to "
                                    << f.tau_end << ") gamma " << s.gamma << ": Sigma/P " << lhs
                                    << ", -(1/phi) dphi/dgamma " << rhs;
      }
    }
  }
  const double area = particle_area(r.final_state);
  for (double c : centres) {
    const FamilyRecord* fam = nullptr;
    for (const FamilyRecord& f : r.families) {
      if (find_sample(f, c)) fam = &f;
    }
    const Sample* s[5] = {};
    bool ok = fam != nullptr;
    for (int k = 0; ok && k < 5; ++k) ok = (s[k] = find_sample(*fam, c + (k - 2) * h)) != nullptr;
    if (!ok) {
      ++split;  // an event inside the stencil
      continue;
    }
    ++used;
    auto d1 = [&](double f_m2, double f_m1, double f_p1, double f_p2) {
      return (8 * (f_p1 - f_m1) - (f_p2 - f_m2)) / (12 * h);  // O(h^4)
    };
    const Sample& s0 = *s[2];
    const double dphi = d1(s[0]->phi, s[1]->phi, s[3]->phi, s[4]->phi);
    const double dU = d1(s[0]->U, s[1]->U, s[3]->U, s[4]->U);
    const double A = area / s0.phi;
    const double exact = dU / A - (s0.P / s0.phi) * dphi;
    const double e_ex = rel(s0.Sigma / s0.P, exact / s0.P);
    max_ex = std::max(max_ex, e_ex);
    EXPECT_LT(e_ex, kTolDilatancyExact) << label << " gamma " << c << ": Sigma " << s0.Sigma
                                   << ", (1/A)(dU/dgamma)_P - (P/phi)(dphi/dgamma)_P " << exact;
    if (low_pressure) {
      const double e_fd = rel(s0.Sigma / s0.P, -dphi / s0.phi);
      max_fd = std::max(max_fd, e_fd);
      EXPECT_LT(e_fd, kTolDilatancy) << label << " gamma " << c << ": Sigma/P " << s0.Sigma / s0.P
                                     << ", -(1/phi) dphi/dgamma (path) " << -dphi / s0.phi;
    }
  }
  st.samples += n;
  st.samples_short += n_short;
  st.max_dev_short = std::max(st.max_dev_short, max_dev_short);
  st.max_c_short = std::max(st.max_c_short, max_c_short);
  st.stencils += used;
  st.stencils_split += split;
  st.max_rel_lr = std::max(st.max_rel_lr, max_lr);
  st.max_rel_fd = std::max(st.max_rel_fd, max_fd);
  st.max_rel_exact = std::max(st.max_rel_exact, max_ex);
  std::printf("[ measured ] dilatancy %s: %d samples max rel (linear response) %.1e; %d samples of short "
              "families: max |deviation| %.1e, max deviation * extent / P %.2f | %d stencils (%d split by "
              "events) max rel (path differences) %.1e, Eq. (6) exact %.1e\n",
              label.c_str(), n, max_lr, n_short, max_dev_short, max_c_short, used, split, max_fd, max_ex);
}

/// What a seed whose start packing cannot be made (the compression protocol's FIRE stalls) does
/// to a case.
enum class NoStart {
  fails,          ///< a test failure (the fast cases)
  is_skipped,     ///< skipped with a line: not under test (the slow decomposition and dilatancy cases)
  is_incomplete,  ///< counted as a path not completed (the slow pressure-balance cases)
};

/// The jammed start packing of one seed of a case, or nullptr (see NoStart).
inline const Packing* start_packing(const PathCase& pc, NoStart no_start, SeedTally& tally) {
  const CompressionResult& j = jammed(pc.N, pc.R, pc.P, pc.seed);
  if (j.converged) return &j.packing;
  if (no_start == NoStart::is_incomplete) {
    tally.no_start(j, seed_label(pc));
    return nullptr;
  }
  if (no_start == NoStart::fails) ADD_FAILURE() << seed_label(pc) << ": " << j.message;
  std::printf("[ measured ] %s: compression failed (%s), seed skipped\n", seed_label(pc).c_str(), j.message.c_str());
  return nullptr;
}

/// The seed loop of the fast and slow path tests: a path with options `o` from the packing of
/// every seed jammed at P (start_packing); each completed path goes to check(path, label), and
/// the tally of completed paths must hold most seeds.
template <class Check>
void for_each_seed_path(int N, double R, double P, const std::vector<std::uint64_t>& seeds, const EngineOptions& o,
                        NoStart no_start, Check&& check) {
  SeedTally tally;
  for (std::uint64_t seed : seeds) {
    const PathCase pc{N, R, P, seed};
    const Packing* start = start_packing(pc, no_start, tally);
    if (start == nullptr) continue;
    const PathResult r = follow_path(*start, o);
    tally.add(r, seed_label(pc));
    if (r.completed) check(r, seed_label(pc));
  }
  tally.expect_most(case_label(N, R, P));
}

/// The pressure-balance case of the fast and slow tests: a fixed-P path (gamma 0 -> tau_end,
/// P_t = P) of every seed, keeping the sample states, checked by check_records and
/// check_pressure_balance.
inline BalanceStats pressure_balance_case(int N, double R, double P, const std::vector<std::uint64_t>& seeds,
                                          double tau_end, const std::vector<double>& sample_at, NoStart no_start) {
  EngineOptions o = path_options(PathKind::pressure, P, tau_end, sample_at, SampleDetail::basic);
  o.keep_sample_states = true;
  BalanceStats st;
  for_each_seed_path(N, R, P, seeds, o, no_start, [&](const PathResult& r, const std::string& label) {
    check_records(r, PathKind::pressure, label);
    check_pressure_balance(r, P, label, st);
  });
  return st;
}

/// The decomposition case of the fast and slow tests: a fixed-P path (gamma 0 -> 0.02, P_t = P) of
/// every seed with SampleDetail::decomposition, checked by check_decomposition.
inline DecompositionStats decomposition_case(int N, double R, double P, const std::vector<std::uint64_t>& seeds,
                                             NoStart no_start) {
  DecompositionStats st;
  for_each_seed_path(N, R, P, seeds,
                     path_options(PathKind::pressure, P, 0.02, {0.005, 0.01, 0.015}, SampleDetail::decomposition),
                     no_start, [&](const PathResult& r, const std::string& label) { check_decomposition(r, label, st); });
  std::printf("[ measured ] decomposition %s: %d samples (+%d at folds), max |G1+G2+G3-G| / scale %.2e, "
              "/ |G| %.2e, min G3 / scale %.1e\n",
              case_label(N, R, P).c_str(), st.samples, st.at_folds, st.max_rel, st.max_rel_G, st.min_G3_over_scale);
  return st;
}

/// The dilatancy case of the fast and slow tests: a fixed-P path (gamma 0 -> 0.02, P_t = P) of
/// every seed, sampled on stencils of step 1e-4 around gamma = 0.004 ... 0.016 and checked by
/// check_dilatancy.
inline DilatancyStats dilatancy_case(int N, double R, double P, const std::vector<std::uint64_t>& seeds,
                                     bool low_pressure, NoStart no_start) {
  const std::vector<double> centres = {0.004, 0.008, 0.012, 0.016};
  const double h = 1e-4;
  DilatancyStats st;
  for_each_seed_path(N, R, P, seeds,
                     path_options(PathKind::pressure, P, 0.02, dilatancy_stencil_points(centres, h), SampleDetail::moduli),
                     no_start, [&](const PathResult& r, const std::string& label) {
                       check_dilatancy(r, P, centres, h, low_pressure, label, st);
                     });
  std::printf("[ measured ] dilatancy %s: %d samples max rel %.1e (+%d in short families: max deviation %.1e, "
              "max deviation * extent / P %.2f) | %d stencils (%d split) max rel path %.1e exact Eq. (6) %.1e\n",
              case_label(N, R, P).c_str(), st.samples, st.max_rel_lr, st.samples_short, st.max_dev_short,
              st.max_c_short, st.stencils, st.stencils_split, st.max_rel_fd, st.max_rel_exact);
  return st;
}

}  // namespace phigamma::test
