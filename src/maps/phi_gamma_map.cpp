// P(phi, gamma) maps: jamming line at P_0, compression columns, merging of families.
#include "maps/phi_gamma_map.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "continuation/compression_path.hpp"
#include "continuation/engine.hpp"
#include "minimize/relax.hpp"
#include "model/affine.hpp"
#include "model/contact_network.hpp"
#include "model/energy.hpp"
#include "model/neighbour_list.hpp"
#include "model/stress.hpp"
#include "mechanics/rattlers.hpp"
#include "protocols/compression.hpp"
#include "protocols/initial_condition.hpp"
#include "util/task_pool.hpp"

namespace phigamma {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Index of the grid value within `tol` of x, or -1.
int grid_index(const Eigen::VectorXd& grid, double x, double tol = 1e-9) {
  const auto it = std::lower_bound(grid.data(), grid.data() + grid.size(), x - tol);
  if (it == grid.data() + grid.size() || std::abs(*it - x) > tol) return -1;
  return static_cast<int>(it - grid.data());
}

std::string backbone_signature(const Packing& p) {
  const auto all = active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), true);
  const FloppyParticles f = find_floppy_particles(p, all);
  return signature(canonical_network(network_of(backbone_terms(all, f)), p));
}

/// Whether phi lies in a gap of the path where the packing was unjammed: between the family a
/// jump change unjammed and the first family of the next segment (start_event -1).
bool unjammed_at(const PathResult& path, double phi) {
  for (std::size_t f = 0; f + 1 < path.families.size(); ++f) {
    const FamilyRecord& a = path.families[f];
    const FamilyRecord& b = path.families[f + 1];
    if (b.start_event < 0 && phi > a.phi_max && phi < b.phi_min) return true;
  }
  return false;
}

MapColumn brute_force_column(const JammingLine& line, int k, const Eigen::VectorXd& phi, bool newton) {
  RelaxOptions ro;
  ro.use_newton = newton;
  MapColumn c;
  c.P = Eigen::VectorXd::Constant(phi.size(), kNaN);
  c.signature.assign(phi.size(), "");
  Packing p = line.states[k];
  for (int j = 0; j < phi.size(); ++j) {
    if (phi[j] < line.phi[k]) {
      c.P[j] = 0.0;
      continue;
    }
    scale_to_phi(p, phi[j]);
    const RelaxResult rr = relax(p, ro);
    if (!rr.converged) {
      c.message = "relaxation failed at phi = " + std::to_string(phi[j]) + ": " + rr.message;
      break;
    }
    c.P[j] = pressure(active_terms(p, find_pair_images(p, 0.0, PairSearch::automatic), false), p.box);
    c.signature[j] = backbone_signature(p);
  }
  return c;
}

}  // namespace

JammingLine trace_jamming_line(const MapConfig& cfg, const Eigen::VectorXd& gamma_grid,
                               const std::function<bool(double, int)>& observer) {
  const CompressionResult cr = compress_to_pressure(random_initial_condition(cfg.N, cfg.R, cfg.seed), cfg.P0);
  if (!cr.converged) throw std::runtime_error("the initial compression to P0 failed: " + cr.message);
  EngineOptions eo;
  eo.kind = PathKind::pressure;
  eo.P_target = cfg.P0;
  eo.tau_end = cfg.gamma_max;
  eo.sample_at.assign(gamma_grid.data(), gamma_grid.data() + gamma_grid.size());
  eo.detail = SampleDetail::moduli;
  eo.keep_sample_states = true;
  eo.observer = observer;
  JammingLine line;
  line.path = follow_path(cr.packing, eo);
  const int n = static_cast<int>(gamma_grid.size());
  line.gamma.assign(gamma_grid.data(), gamma_grid.data() + n);
  line.phi.assign(n, kNaN);
  line.family.assign(n, -1);
  line.states.assign(n, Packing{});
  for (const FamilyRecord& f : line.path.families) {
    for (std::size_t s = 0; s < f.samples.size(); ++s) {
      const int k = grid_index(gamma_grid, f.samples[s].gamma, 1e-12);
      if (k < 0 || line.family[k] >= 0) continue;  // family ends, or a state already taken
      line.phi[k] = f.samples[s].phi;
      line.family[k] = f.id;
      line.states[k] = f.sample_states[s];
    }
  }
  return line;
}

Eigen::VectorXd phi_grid(const MapConfig& cfg, const JammingLine& line) {
  double lo = cfg.phi_min, hi = cfg.phi_max;
  double jmin = INFINITY, jmax = -INFINITY;
  for (double v : line.phi) {
    if (std::isfinite(v)) {
      jmin = std::min(jmin, v);
      jmax = std::max(jmax, v);
    }
  }
  if (std::isnan(lo)) lo = jmin - cfg.phi_below;
  if (std::isnan(hi)) hi = jmax + cfg.phi_above;
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
    throw std::runtime_error("empty packing-fraction range for the map");
  }
  return Eigen::VectorXd::LinSpaced(cfg.n_phi, lo, hi);
}

MapColumn compute_column(const MapConfig& cfg, const JammingLine& line, int k, const Eigen::VectorXd& phi) {
  if (line.family[k] < 0) {
    MapColumn c;
    c.P = Eigen::VectorXd::Constant(phi.size(), kNaN);
    c.signature.assign(phi.size(), "");
    c.message = "no state on the jamming line at this strain";
    return c;
  }
  if (cfg.method == "brute_force" || cfg.method == "brute_force_fire") {
    return brute_force_column(line, k, phi, cfg.method == "brute_force");
  }
  MapColumn c;
  c.P = Eigen::VectorXd::Constant(phi.size(), kNaN);
  c.signature.assign(phi.size(), "");
  EngineOptions eo;
  eo.kind = PathKind::gamma;
  eo.tau_end = phi[phi.size() - 1];
  for (int j = 0; j < phi.size(); ++j) {
    if (phi[j] < line.phi[k]) {
      c.P[j] = 0.0;  // below the jamming line (P < P_0 there: unjammed to the map's resolution)
    } else {
      eo.sample_at.push_back(phi[j]);
    }
  }
  eo.detail = SampleDetail::basic;
  eo.family_curvature = false;
  eo.interpolate_samples = true;
  // A jump change can unjam the packing: it is unjammed (P = 0) until compression jams it again
  // at P_0, where the path goes on.
  c.path = follow_compression(line.states[k], eo, cfg.P0);
  // Grid points between a jump that unjammed and the re-jammed state: P = 0.
  for (const FamilyRecord& f : c.path.families) {
    for (const Sample& s : f.samples) {
      const int j = grid_index(phi, s.phi);
      if (j < 0 || !c.signature[j].empty()) continue;
      c.P[j] = s.P;
      c.signature[j] = f.signature;
    }
  }
  for (int j = 0; j < phi.size(); ++j) {
    if (std::isnan(c.P[j]) && phi[j] >= line.phi[k] && unjammed_at(c.path, phi[j])) c.P[j] = 0.0;
  }
  if (!c.path.completed) c.message = c.path.message;
  return c;
}

void compact_column(MapColumn& c) {
  for (FamilyRecord& f : c.path.families) {
    if (f.samples.size() > 2) f.samples.erase(f.samples.begin() + 1, f.samples.end() - 1);
    f.sample_states.clear();
    f.first_state = Packing{};
  }
  for (EventRecord& e : c.path.events) e.before = e.after = Packing{};
  c.path.final_state = Packing{};
}

void compute_columns(const MapConfig& cfg, const JammingLine& line, const Eigen::VectorXd& phi,
                     const std::vector<char>& todo, const std::function<bool(int, MapColumn&&)>& done) {
  std::vector<int> queue;
  for (int k = 0; k < static_cast<int>(todo.size()); ++k) {
    if (todo[k]) queue.push_back(k);
  }
  run_tasks(
      queue, cfg.threads, [&](int k) { return compute_column(cfg, line, k, phi); },
      [&](int k, MapColumn&& c) { return done(k, std::move(c)); });
}

PhiGammaMap assemble_map(const MapConfig& cfg, const Eigen::VectorXd& phi, const Eigen::VectorXd& gamma,
                         JammingLine line, std::vector<MapColumn> columns) {
  PhiGammaMap m;
  m.config = cfg;
  m.phi = phi;
  m.gamma = gamma;
  m.merged.completed = true;
  std::map<std::string, int> id_of;
  // Merge one path (the columns compacted): families by signature, events renumbered.
  auto merge = [&](const PathResult& path) -> std::vector<int> {
    std::vector<int> map_id(path.families.size(), -1);
    const int event_offset = static_cast<int>(m.merged.events.size());
    for (std::size_t f = 0; f < path.families.size(); ++f) {
      FamilyRecord rec = path.families[f];
      rec.sample_states.clear();
      auto it = id_of.find(rec.signature);
      if (it == id_of.end()) {
        FamilyRecord copy = std::move(rec);
        copy.id = static_cast<int>(m.merged.families.size());
        if (copy.start_event >= 0) copy.start_event += event_offset;
        if (copy.end_event >= 0) copy.end_event += event_offset;
        it = id_of.emplace(copy.signature, copy.id).first;
        m.merged.families.push_back(std::move(copy));
      } else {
        FamilyRecord& into = m.merged.families[it->second];
        into.samples.insert(into.samples.end(), rec.samples.begin(), rec.samples.end());
        into.extend_ranges(rec);
        // The class comes from the fixed-P curvature, known for families of the jamming line.
        if (!std::isfinite(into.curvature) && std::isfinite(rec.curvature)) {
          into.curvature = rec.curvature;
          into.klass = rec.klass;
        }
      }
      map_id[f] = it->second;
    }
    for (EventRecord e : path.events) {
      if (e.family_before >= 0) e.family_before = map_id[e.family_before];
      if (e.family_after >= 0) e.family_after = map_id[e.family_after];
      m.merged.events.push_back(std::move(e));
    }
    m.merged.steps += path.steps;
    m.merged.rejected_steps += path.rejected_steps;
    if (!path.completed && m.merged.completed) {
      m.merged.completed = false;
      m.merged.message = path.message;
    }
    return map_id;
  };
  const std::vector<int> line_ids = merge(line.path);
  for (int& f : line.family) f = f >= 0 ? line_ids[f] : -1;
  const int ng = static_cast<int>(gamma.size()), np = static_cast<int>(phi.size());
  m.P = Eigen::MatrixXd::Constant(ng, np, kNaN);
  m.family = decltype(m.family)::Constant(ng, np, -1);
  for (int k = 0; k < ng; ++k) {
    MapColumn& c = columns[k];
    // Before the merge: a column without a computed path (no state on the line) has an empty,
    // incomplete path, which would mark the map incomplete with no reason.
    if (!c.message.empty() && m.merged.completed) {
      m.merged.completed = false;
      m.merged.message = "column " + std::to_string(k) + ": " + c.message;
    }
    compact_column(c);
    merge(c.path);
    for (int j = 0; j < np; ++j) {
      m.P(k, j) = c.P[j];
      if (c.signature[j].empty()) continue;
      auto it = id_of.find(c.signature[j]);
      if (it == id_of.end()) {  // brute force: networks only known by signature
        FamilyRecord f;
        f.id = static_cast<int>(m.merged.families.size());
        f.path = PathKind::gamma;
        f.signature = c.signature[j];
        f.curvature = kNaN;
        f.G0 = f.eta = f.G0_err = f.eta_err = f.G0_na = f.eta_na = kNaN;
        f.reset_ranges();
        f.extend_ranges(gamma[k], phi[j], c.P[j]);
        it = id_of.emplace(f.signature, f.id).first;
        m.merged.families.push_back(std::move(f));
      }
      m.family(k, j) = it->second;
    }
  }
  m.line = std::move(line);
  m.columns = std::move(columns);
  return m;
}

}  // namespace phigamma
