#include "ensemble/ensemble_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ensemble/modulus_split.hpp"

namespace phigamma {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The finite values added, with their mean, standard error and median.
struct Values {
  std::vector<double> v;
  void add(double x) {
    if (std::isfinite(x)) v.push_back(x);
  }
  int n() const { return static_cast<int>(v.size()); }
  double mean() const {
    if (v.empty()) return kNaN;
    double sum = 0;
    for (double x : v) sum += x;
    return sum / n();
  }
  double error() const {
    if (n() < 2) return kNaN;
    const double m = mean();
    double ss = 0;
    for (double x : v) ss += (x - m) * (x - m);
    return std::sqrt(ss / (n() - 1) / n());
  }
  double median() const {
    if (v.empty()) return kNaN;
    std::vector<double> w = v;
    const std::size_t m = w.size() / 2;
    std::nth_element(w.begin(), w.begin() + m, w.end());
    if (w.size() % 2) return w[m];
    return 0.5 * (w[m] + *std::max_element(w.begin(), w.begin() + m));
  }
};

double fraction(int k, int n) { return n > 0 ? static_cast<double>(k) / n : kNaN; }

}  // namespace

EnsembleStatistics ensemble_statistics(const std::vector<SeedResult>& seeds, const std::vector<double>& pressures) {
  EnsembleStatistics s;
  const std::size_t n = pressures.size();
  s.P = pressures;
  s.seeds = static_cast<int>(seeds.size());
  std::vector<Values> G(n), Gna(n), Gf(n), Gr(n);
  std::vector<int> up(n, 0), upward(n, 0), with_eta(n, 0);
  Values G0;
  int eta_pos = 0, eta_na_pos = 0, eta_na_n = 0, jumps = 0;
  for (const SeedResult& r : seeds) {
    s.started += r.started ? 1 : 0;
    s.completed += r.completed ? 1 : 0;
    for (std::size_t k = 0; k < n && k < r.G.size(); ++k) {
      if (!std::isfinite(r.G[k])) continue;
      G[k].add(r.G[k]);
      Gna[k].add(r.G_nonaffine[k]);
      Gf[k].add(r.G_f[k]);
      Gr[k].add(r.G_r[k]);
      upward[k] += r.klass[k] > 0 ? 1 : 0;
      if (std::isfinite(r.eta[k])) {
        ++with_eta[k];
        up[k] += r.eta[k] > 0 ? 1 : 0;
      }
    }
    if (r.started && !r.family.empty() && r.family[0] >= 0) G0.add(r.path.families[r.family[0]].G0);
    for (std::size_t f = 0; f < r.path.families.size(); ++f) {
      const FamilyRecord& fam = r.path.families[f];
      if (!std::isfinite(fam.eta)) continue;
      auto& F = s.families;
      F.seed.push_back(r.seed);
      F.family.push_back(static_cast<int>(f));
      F.klass.push_back(curvature_class(fam));
      F.samples.push_back(static_cast<int>(fam.samples.size()));
      F.G0.push_back(fam.G0);
      F.eta.push_back(fam.eta);
      F.G0_nonaffine.push_back(fam.G0_na);
      F.eta_nonaffine.push_back(fam.eta_na);
      F.P_min.push_back(fam.P_min);
      F.P_max.push_back(fam.P_max);
      eta_pos += fam.eta > 0 ? 1 : 0;
      if (std::isfinite(fam.eta_na)) {
        ++eta_na_n;
        eta_na_pos += fam.eta_na > 0 ? 1 : 0;
      }
    }
    // Delta G of each change as the split takes it (finite at folds, see change_in_G).
    std::vector<double> dG;
    for (const EventRecord& e : r.path.events) dG.push_back(e.dG);
    for (std::size_t f = 0; f < r.path.families.size(); ++f) {
      const int e = r.path.families[f].start_event;
      if (e >= 0 && e < static_cast<int>(dG.size())) dG[e] = change_in_G(r.path, static_cast<int>(f));
    }
    for (const EventRecord& e : r.path.events) {
      auto& E = s.events;
      E.seed.push_back(r.seed);
      E.point.push_back(e.point ? 1 : 0);
      E.kind.push_back(to_string(e.kind));
      E.P.push_back(e.P);
      E.dU.push_back(e.dU);
      E.dG.push_back(dG[&e - r.path.events.data()]);
      if (e.P > s.window_lo && e.P < s.window_hi) {
        ++s.window_events;
        jumps += e.point ? 0 : 1;
      }
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    s.n.push_back(G[k].n());
    s.G.push_back(G[k].mean());
    s.G_err.push_back(G[k].error());
    s.G_nonaffine.push_back(Gna[k].mean());
    s.G_f.push_back(Gf[k].mean());
    s.G_r.push_back(Gr[k].mean());
    s.G_median.push_back(G[k].median());
    s.G_f_median.push_back(Gf[k].median());
    s.G_r_median.push_back(Gr[k].median());
    s.p_up.push_back(fraction(up[k], with_eta[k]));
    s.p_upward_curvature.push_back(fraction(upward[k], G[k].n()));
  }
  s.G0 = G0.mean();
  s.G0_err = G0.error();
  s.n_G0 = G0.n();
  s.frac_eta_positive = fraction(eta_pos, static_cast<int>(s.families.eta.size()));
  s.frac_eta_nonaffine_positive = fraction(eta_na_pos, eta_na_n);
  s.jump_fraction = fraction(jumps, s.window_events);
  // Fit <G>(P), weighted by its standard errors where every point has one.
  std::vector<double> fP, fG, fE;
  bool errors = true;
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(s.G[k])) continue;
    fP.push_back(s.P[k]);
    fG.push_back(s.G[k]);
    fE.push_back(s.G_err[k]);
    errors = errors && std::isfinite(s.G_err[k]) && s.G_err[k] > 0;
  }
  if (!errors) fE.clear();
  if (fP.size() >= 6) s.fit = fit_scaling(fP, fG, true, fE);
  if (fP.size() >= 4) s.fit_c0 = fit_scaling(fP, fG, false, fE);
  return s;
}

}  // namespace phigamma
