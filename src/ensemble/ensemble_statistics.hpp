// Statistics of an ensemble of seeds (issue 6; seed paper Sec. III C-E): <G(P)> and its family /
// rearrangement split, p_up(P), the distributions of eta and eta', the Delta G - Delta U scatter of
// network changes, and the fit of the scaling form to <G>(P).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "analysis/scaling_fit.hpp"
#include "ensemble/seed_run.hpp"

namespace phigamma {

struct EnsembleStatistics {
  int seeds = 0, started = 0, completed = 0;
  /// On the pressure grid: means over the seeds with a value at P_k (n[k] of them), the
  /// standard error of <G>, and fractions of those seeds whose family at P_k has eta > 0
  /// (p_up: G increases with P) and whose family is upward curved (p_upward_curvature).
  std::vector<double> P, G, G_err, G_nonaffine, G_f, G_r, p_up, p_upward_curvature;
  std::vector<int> n;
  /// Medians over the same seeds: robust to the rare changes into barely stable networks, whose
  /// linear-response G (~ 1/lambda_min) can dominate the means (the medians do not add up).
  std::vector<double> G_median, G_f_median, G_r_median;
  /// <G0> over the started seeds: G0 of the G = G0 + eta P fit of the family at P_0.
  double G0 = 0, G0_err = 0;
  int n_G0 = 0;
  /// Every family of every seed with a finite eta (G = G0 + eta P and G' = G0' + eta' P fits).
  struct Families {
    std::vector<std::uint64_t> seed;
    std::vector<int> family, klass, samples;
    std::vector<double> G0, eta, G0_nonaffine, eta_nonaffine, P_min, P_max;
  } families;
  double frac_eta_positive = 0, frac_eta_nonaffine_positive = 0;
  /// Every network change of every seed; dG as G_r takes it (change_in_G).
  struct Events {
    std::vector<std::uint64_t> seed;
    std::vector<int> point;  ///< 1 point change, 0 jump change
    std::vector<std::string> kind;
    std::vector<double> P, dU, dG;
  } events;
  /// Jump changes among the changes with window_lo < P < window_hi.
  double window_lo = 1e-3, window_hi = 1e-2, jump_fraction = 0;
  int window_events = 0;
  ScalingFit fit;     ///< <G> = G0 + b P^chi / (1 + c P^(chi - beta)), weighted by G_err
  ScalingFit fit_c0;  ///< c = 0: <G> = G0 + b P^chi
};

/// From the seeds (in any order; they are used in the order given) on the grid `pressures`.
EnsembleStatistics ensemble_statistics(const std::vector<SeedResult>& seeds, const std::vector<double>& pressures);

}  // namespace phigamma
