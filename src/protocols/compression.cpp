// Compression protocol of the seed paper: step, relax, measure, halve on overshoot.
#include "protocols/compression.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "model/affine.hpp"
#include "model/crossings.hpp"
#include "model/neighbour_list.hpp"
#include "model/stress.hpp"
#include "model/terms.hpp"

namespace phigamma {
namespace {
constexpr double kSmallestStep = 1e-15;  ///< Delta phi / phi below which the step is not halved further
/// An unfinished trial is an overshoot if max |force| < kStalledBalance P and P is more than
/// kStalledPastTarget P_t past the target (CompressionOptions::max_failed_relaxations).
constexpr double kStalledBalance = 1e-4;
constexpr double kStalledPastTarget = 0.1;
}  // namespace

double pressure_of(const Packing& p) {
  return pressure(active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), false), p.box);
}

CompressionResult compress_to_pressure(const Packing& start, double P_t, const CompressionOptions& opt,
                                       const CompressionObserver& observer) {
  if (!(P_t > 0) || !std::isfinite(P_t)) {
    throw std::invalid_argument("target pressure must be positive and finite");
  }
  CompressionResult res;
  res.target = P_t;
  Packing cur = start;
  auto relax_and_measure = [&](Packing& p, double& P) {
    const RelaxResult rr = relax(p, opt.relax);
    res.fire_iterations += rr.fire_iterations;
    res.newton_iterations += rr.newton_iterations;
    res.max_force = rr.max_force;
    P = rr.jammed ? pressure_of(p) : 0.0;
    if (!rr.converged) res.message = rr.message;
    return rr.converged;
  };
  // Where FIRE has failed on the start or on more trials than the protocol discards, trust-region
  // Newton from where FIRE stopped (relax_trust_region: not the paper's dynamics, so it runs only
  // where the compression used to fail).
  auto trust_region_rescue = [&](Packing& p, double& P) {
    if (!opt.trust_region_rescue) return false;
    const RelaxResult rr = relax_trust_region(p, opt.relax);
    res.newton_iterations += rr.newton_iterations;
    if (!rr.converged) {
      res.message += "; then " + rr.message;
      return false;
    }
    ++res.rescued_relaxations;
    res.max_force = rr.max_force;
    res.message.clear();
    P = rr.jammed ? pressure_of(p) : 0.0;
    return true;
  };
  double P_cur = 0;
  if (!relax_and_measure(cur, P_cur) && !trust_region_rescue(cur, P_cur)) {
    res.packing = cur;
    return res;
  }
  // Compress while below the target; if the start is above it, decompress with the mirror rule.
  double direction = P_cur <= P_t ? 1.0 : -1.0;
  double step = opt.dphi_over_phi;
  auto on_far_side = [&](double P) { return direction > 0 ? P > P_t : P < P_t; };
  double max_force_cur = res.max_force;
  struct Trial {
    Packing packing;
    double P, max_force;
  };
  std::optional<Trial> far;  // the last trial on the far side of the target since the last turn
  while (std::abs(P_cur - P_t) >= opt.pressure_tol * P_t) {
    if (step < kSmallestStep && far && res.turns < opt.max_turns) {
      // Every trial, however small, lands on the far side: the state's family ends (a fold)
      // between it and the target, and the far side is another family or unjammed. Go on from
      // the far side's state, the other way.
      cur = std::move(far->packing);
      P_cur = far->P;
      max_force_cur = far->max_force;
      far.reset();
      direction = -direction;
      step = opt.dphi_over_phi;
      ++res.turns;
      continue;
    }
    if (res.steps >= opt.max_steps || step < kSmallestStep) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "compression did not reach the target pressure (step %.3g, P = %.6g)",
                    step, P_cur);
      res.message = buf;
      res.packing = cur;
      res.pressure = P_cur;
      return res;
    }
    ++res.steps;
    Packing trial = cur;
    scale_to_phi(trial, packing_fraction(cur) * (1.0 + direction * step));
    double P_trial = 0;
    const bool ok = relax_and_measure(trial, P_trial);
    if (observer && !observer(res.steps, packing_fraction(trial), P_trial)) {
      res.message = "aborted";
      res.packing = cur;
      return res;
    }
    if (!ok) {
      // FIRE did not finish. If the forces already balance to 1e-4 of the trial's pressure, which
      // is beyond the target by more than 10 %, finishing the relaxation would move P far less:
      // an overshoot, halved like one (not kept as `far`: it is no minimum) and not counted as a
      // failure. (N = 64, R = 1.5, P0 = 1e-7: trials past jamming stall at max force ~2e-13 with
      // P = 2 P_t, and three of them ended the compression.) Else the trial is discarded while
      // the protocol allows it, then finished by trust region, or the compression fails.
      const bool stalled_overshoot = res.max_force < kStalledBalance * P_trial && on_far_side(P_trial) &&
                                     std::abs(P_trial - P_t) > kStalledPastTarget * P_t;
      if (stalled_overshoot || res.failed_relaxations < opt.max_failed_relaxations) {
        ++(stalled_overshoot ? res.stalled_overshoots : res.failed_relaxations);
        res.message.clear();
        step *= 0.5;
        ++res.halvings;
        continue;
      }
      if (!trust_region_rescue(trial, P_trial)) {
        res.packing = cur;
        res.pressure = P_cur;
        return res;
      }
    }
    if (on_far_side(P_trial) && std::abs(P_trial - P_t) >= opt.pressure_tol * P_t) {
      far = Trial{std::move(trial), P_trial, res.max_force};
      step *= 0.5;
      ++res.halvings;
      continue;
    }
    cur = std::move(trial);
    P_cur = P_trial;
    max_force_cur = res.max_force;
  }
  res.packing = cur;
  res.pressure = P_cur;
  res.max_force = max_force_cur;
  if (has_crossed_segments(cur)) {
    res.message = "the packing has crossed segments (a spurious minimum of the contact model)";
    return res;
  }
  res.converged = true;
  return res;
}

std::vector<double> log_spaced(double lo, double hi, int n) {
  if (n < 1 || !(lo > 0) || !(hi >= lo)) {
    throw std::invalid_argument("pressure range must satisfy 0 < P_lo <= P_hi and n >= 1");
  }
  std::vector<double> out(n);
  for (int k = 0; k < n; ++k) {
    out[k] = n == 1 ? lo : std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * k / (n - 1));
  }
  return out;
}

std::vector<CompressionResult> pressure_ladder(const Packing& start, const std::vector<double>& targets,
                                               const CompressionOptions& opt,
                                               const CompressionObserver& observer) {
  std::vector<CompressionResult> out;
  Packing cur = start;
  for (double P_t : targets) {
    out.push_back(compress_to_pressure(cur, P_t, opt, observer));
    if (!out.back().converged) break;
    cur = out.back().packing;
  }
  return out;
}

}  // namespace phigamma
