#include "ensemble/seed_run.hpp"

#include <cmath>
#include <limits>

#include "continuation/compression_path.hpp"
#include "ensemble/modulus_split.hpp"
#include "model/packing.hpp"
#include "protocols/compression.hpp"
#include "protocols/initial_condition.hpp"

namespace phigamma {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kGridTol = 1e-4;  ///< relative; the start packing is within 1e-5 of P_0
}  // namespace

std::vector<double> EnsembleConfig::pressures() const { return log_spaced(P0, P_max, n_pressures); }

std::vector<std::uint64_t> EnsembleConfig::seeds() const {
  std::vector<std::uint64_t> s;
  for (int i = 0; i < n_seeds; ++i) s.push_back(seed_first + static_cast<std::uint64_t>(i));
  return s;
}

int curvature_class(const FamilyRecord& f) { return f.klass == "upward" ? 1 : f.klass == "downward" ? -1 : 0; }

void sample_on_grid(SeedResult& r, const std::vector<double>& pressures) {
  const std::size_t n = pressures.size();
  r.G.assign(n, kNaN);
  r.G_nonaffine.assign(n, kNaN);
  r.G_f.assign(n, kNaN);
  r.G_r.assign(n, kNaN);
  r.eta.assign(n, kNaN);
  r.eta_nonaffine.assign(n, kNaN);
  r.family.assign(n, -1);
  r.klass.assign(n, 0);
  const ModulusSplit split = split_modulus(r.path);
  // Samples in path order, each with its index in its family (the split skips samples without G).
  std::vector<const Sample*> sample;
  for (const FamilyRecord& f : r.path.families) {
    for (const Sample& s : f.samples) {
      if (std::isfinite(s.G)) sample.push_back(&s);
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < split.P.size(); ++i) {
      if (!(std::abs(split.P[i] / pressures[k] - 1) < kGridTol)) continue;
      const FamilyRecord& f = r.path.families[split.family[i]];
      r.G[k] = split.G[i];
      r.G_nonaffine[k] = sample[i]->G_nonaffine;
      r.G_f[k] = split.G_f[i];
      r.G_r[k] = split.G_r[i];
      r.eta[k] = f.eta;
      r.eta_nonaffine[k] = f.eta_na;
      r.family[k] = split.family[i];
      r.klass[k] = curvature_class(f);
      break;
    }
  }
}

SeedResult run_seed(const EnsembleConfig& cfg, std::uint64_t seed) {
  SeedResult r;
  r.seed = seed;
  r.phi0 = kNaN;
  const std::vector<double> pressures = cfg.pressures();
  const CompressionResult cr = compress_to_pressure(random_initial_condition(cfg.N, cfg.R, seed), cfg.P0);
  if (!cr.converged) {
    r.message = "no start packing: the compression to P0 failed: " + cr.message;
    sample_on_grid(r, pressures);
    return r;
  }
  r.started = true;
  r.phi0 = packing_fraction(cr.packing);
  EngineOptions eo;
  eo.kind = PathKind::gamma;
  eo.tau_end = 0.99;  // never reached: the path stops at P_max
  eo.stop_pressure = cfg.P_max;
  eo.sample_pressures = pressures;
  eo.detail = SampleDetail::moduli;
  eo.max_step = cfg.max_step;
  r.path = follow_compression(cr.packing, eo, cfg.P0);
  r.completed = r.path.completed;
  r.message = r.path.completed ? "" : r.path.message;
  for (EventRecord& e : r.path.events) e.before = e.after = Packing{};
  r.path.final_state = Packing{};
  sample_on_grid(r, pressures);
  return r;
}

}  // namespace phigamma
