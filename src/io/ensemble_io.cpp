#include "io/ensemble_io.hpp"

#include <cstdio>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/family_io.hpp"
#include "io/h5_util.hpp"
#include "io/json_config.hpp"

namespace phigamma {
namespace {

std::vector<std::int64_t> to_int64(const std::vector<int>& v) { return {v.begin(), v.end()}; }
std::vector<int> to_int(const std::vector<std::int64_t>& v) { return {v.begin(), v.end()}; }
std::vector<double> to_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

void write_seed(const H5::Group& g, const SeedResult& r) {
  h5::write_int64_attribute(g, "seed", static_cast<std::int64_t>(r.seed));
  h5::write_int64_attribute(g, "started", r.started ? 1 : 0);
  h5::write_int64_attribute(g, "completed", r.completed ? 1 : 0);
  h5::write_string_attribute(g, "message", r.message);
  h5::write_double_attribute(g, "phi0", r.phi0);
  h5::write_int64_attribute(g, "steps", r.path.steps);
  h5::write_int64_attribute(g, "rejected_steps", r.path.rejected_steps);
  h5::write_double_dataset(g, "G", r.G);
  h5::write_double_dataset(g, "G_nonaffine", r.G_nonaffine);
  h5::write_double_dataset(g, "G_f", r.G_f);
  h5::write_double_dataset(g, "G_r", r.G_r);
  h5::write_double_dataset(g, "eta", r.eta);
  h5::write_double_dataset(g, "eta_nonaffine", r.eta_nonaffine);
  h5::write_int64_dataset(g, "family", to_int64(r.family));
  h5::write_int64_dataset(g, "class", to_int64(r.klass));
  const std::vector<char> no_states(r.path.events.size(), 0);
  write_families_and_events(g, r.path.families, r.path.events, &no_states);
}

SeedResult read_seed(const H5::Group& g) {
  SeedResult r;
  r.seed = static_cast<std::uint64_t>(h5::read_int64_attribute(g, "seed"));
  r.started = h5::read_int64_attribute(g, "started") != 0;
  r.completed = h5::read_int64_attribute(g, "completed") != 0;
  r.message = h5::read_string_attribute(g, "message");
  r.phi0 = h5::read_double_attribute(g, "phi0");
  r.path.steps = h5::read_int64_attribute(g, "steps");
  r.path.rejected_steps = h5::read_int64_attribute(g, "rejected_steps");
  r.path.completed = r.completed;
  r.G = to_vector(h5::read_double_dataset(g, "G"));
  r.G_nonaffine = to_vector(h5::read_double_dataset(g, "G_nonaffine"));
  r.G_f = to_vector(h5::read_double_dataset(g, "G_f"));
  r.G_r = to_vector(h5::read_double_dataset(g, "G_r"));
  r.eta = to_vector(h5::read_double_dataset(g, "eta"));
  r.eta_nonaffine = to_vector(h5::read_double_dataset(g, "eta_nonaffine"));
  r.family = to_int(h5::read_int64_dataset(g, "family"));
  r.klass = to_int(h5::read_int64_dataset(g, "class"));
  const std::size_t n = r.G.size();
  for (std::size_t len : {r.G_nonaffine.size(), r.G_f.size(), r.G_r.size(), r.eta.size(), r.eta_nonaffine.size(),
                          r.family.size(), r.klass.size()}) {
    if (len != n) throw std::runtime_error("grid datasets of unequal length in " + h5::describe(g));
  }
  read_families_and_events(g, r.path.families, r.path.events);
  for (int f : r.family) {
    if (f >= static_cast<int>(r.path.families.size())) throw std::runtime_error("family index out of range in " + h5::describe(g));
  }
  return r;
}

void write_fit(const H5::Group& g, const ScalingFit& f) {
  h5::write_int64_attribute(g, "valid", f.valid ? 1 : 0);
  h5::write_int64_attribute(g, "crossover", f.crossover ? 1 : 0);
  const std::pair<const char*, double> v[] = {{"G0", f.G0},       {"b", f.b},         {"chi", f.chi},
                                              {"c", f.c},         {"beta", f.beta},   {"G0_err", f.G0_err},
                                              {"b_err", f.b_err}, {"chi_err", f.chi_err}, {"c_err", f.c_err},
                                              {"beta_err", f.beta_err}, {"chi2", f.chi2}};
  for (const auto& [name, value] : v) h5::write_double_attribute(g, name, value);
  h5::write_int64_attribute(g, "n", f.n);
  h5::write_string_attribute(g, "message", f.message);
}

void write_statistics(const H5::Group& g, const EnsembleStatistics& s) {
  h5::write_int64_attribute(g, "seeds", s.seeds);
  h5::write_int64_attribute(g, "started", s.started);
  h5::write_int64_attribute(g, "completed", s.completed);
  h5::write_double_dataset(g, "P", s.P);
  h5::write_int64_dataset(g, "n", to_int64(s.n));
  h5::write_double_dataset(g, "G", s.G);
  h5::write_double_dataset(g, "G_err", s.G_err);
  h5::write_double_dataset(g, "G_nonaffine", s.G_nonaffine);
  h5::write_double_dataset(g, "G_f", s.G_f);
  h5::write_double_dataset(g, "G_r", s.G_r);
  h5::write_double_dataset(g, "G_median", s.G_median);
  h5::write_double_dataset(g, "G_f_median", s.G_f_median);
  h5::write_double_dataset(g, "G_r_median", s.G_r_median);
  h5::write_double_dataset(g, "p_up", s.p_up);
  h5::write_double_dataset(g, "p_upward_curvature", s.p_upward_curvature);
  h5::write_double_attribute(g, "G0", s.G0);
  h5::write_double_attribute(g, "G0_err", s.G0_err);
  h5::write_int64_attribute(g, "n_G0", s.n_G0);
  h5::write_double_attribute(g, "frac_eta_positive", s.frac_eta_positive);
  h5::write_double_attribute(g, "frac_eta_nonaffine_positive", s.frac_eta_nonaffine_positive);
  h5::write_double_attribute(g, "window_lo", s.window_lo);
  h5::write_double_attribute(g, "window_hi", s.window_hi);
  h5::write_double_attribute(g, "jump_fraction", s.jump_fraction);
  h5::write_int64_attribute(g, "window_events", s.window_events);
  const H5::Group fg = h5::require_group(g, "families");
  const auto& F = s.families;
  h5::write_int64_dataset(fg, "seed", std::vector<std::int64_t>(F.seed.begin(), F.seed.end()));
  h5::write_int64_dataset(fg, "family", to_int64(F.family));
  h5::write_int64_dataset(fg, "class", to_int64(F.klass));
  h5::write_int64_dataset(fg, "samples", to_int64(F.samples));
  h5::write_double_dataset(fg, "G0", F.G0);
  h5::write_double_dataset(fg, "eta", F.eta);
  h5::write_double_dataset(fg, "G0_nonaffine", F.G0_nonaffine);
  h5::write_double_dataset(fg, "eta_nonaffine", F.eta_nonaffine);
  h5::write_double_dataset(fg, "P_min", F.P_min);
  h5::write_double_dataset(fg, "P_max", F.P_max);
  const H5::Group eg = h5::require_group(g, "events");
  const auto& E = s.events;
  h5::write_int64_dataset(eg, "seed", std::vector<std::int64_t>(E.seed.begin(), E.seed.end()));
  h5::write_int64_dataset(eg, "point", to_int64(E.point));
  h5::write_string_dataset(eg, "kind", E.kind);
  h5::write_double_dataset(eg, "P", E.P);
  h5::write_double_dataset(eg, "dU", E.dU);
  h5::write_double_dataset(eg, "dG", E.dG);
  write_fit(h5::require_group(g, "fit"), s.fit);
  write_fit(h5::require_group(g, "fit_c0"), s.fit_c0);
}

}  // namespace

EnsembleConfig read_ensemble_config(const std::string& path) {
  const JsonConfig j(path, "ensemble config",
                     {"name", "N", "R", "seed_first", "n_seeds", "P0", "P_max", "n_pressures", "max_step", "threads",
                      "comment"});
  EnsembleConfig c;
  c.name = j.get<std::string>("name", c.name);
  c.N = j.get<int>("N", c.N);
  c.R = j.get<double>("R", c.R);
  c.seed_first = j.get<std::uint64_t>("seed_first", c.seed_first);
  c.n_seeds = j.get<int>("n_seeds", c.n_seeds);
  c.P0 = j.get<double>("P0", c.P0);
  c.P_max = j.get<double>("P_max", c.P_max);
  c.n_pressures = j.get<int>("n_pressures", c.n_pressures);
  c.max_step = j.get<double>("max_step", c.max_step);
  c.threads = j.get<int>("threads", c.threads);
  if (c.N < 2 || c.N % 2) j.fail("N must be even and >= 2");
  if (!(c.R >= 1)) j.fail("R must be >= 1");
  if (c.n_seeds < 1) j.fail("n_seeds must be >= 1");
  if (!(c.P0 > 0) || !(c.P_max > c.P0)) j.fail("need 0 < P0 < P_max");
  if (c.n_pressures < 2) j.fail("n_pressures must be >= 2");
  if (!(c.max_step > 0)) j.fail("max_step must be > 0");
  if (c.threads < 0) j.fail("threads must be >= 0");
  return c;
}

nlohmann::ordered_json to_json(const EnsembleConfig& c) {
  return {{"name", c.name}, {"N", c.N},           {"R", c.R},         {"seed_first", c.seed_first},
          {"n_seeds", c.n_seeds}, {"P0", c.P0},   {"P_max", c.P_max}, {"n_pressures", c.n_pressures},
          {"max_step", c.max_step}, {"threads", c.threads}};
}

std::string seed_physics_key(const EnsembleConfig& c) {
  const nlohmann::ordered_json j = {{"N", c.N},         {"R", c.R},
                                    {"P0", c.P0},       {"P_max", c.P_max},
                                    {"n_pressures", c.n_pressures}, {"max_step", c.max_step}};
  return j.dump();
}

std::string seed_file_path(const std::string& dir, std::uint64_t seed) {
  char name[48];
  std::snprintf(name, sizeof name, "seed_%08llu.h5", static_cast<unsigned long long>(seed));
  return dir + "/" + name;
}

void write_seed_file(const std::string& path, const SeedResult& r, const std::string& physics_key,
                     const Provenance& prov) {
  AtomicOutput out(path);
  {
    H5::H5File file = h5::create_file(out.temp_path());
    write_provenance(file, prov);
    h5::write_string_attribute(file, "physics", physics_key);
    write_seed(file, r);
    h5::close_file(file);
  }
  out.commit();
}

SeedResult read_seed_file(const std::string& path, const std::string& physics_key) {
  const H5::H5File file = h5::open_file(path);
  if (h5::read_string_attribute(file, "physics") != physics_key) {
    throw std::runtime_error("seed file '" + path + "' was made with another configuration (" +
                             h5::read_string_attribute(file, "physics") + "); rerun with --fresh");
  }
  return read_seed(file);
}

void write_ensemble_file(const std::string& path, const EnsembleConfig& cfg, const std::vector<SeedResult>& seeds,
                         const EnsembleStatistics& stats, const Provenance& prov) {
  AtomicOutput out(path);
  {
    H5::H5File file = h5::create_file(out.temp_path());
    write_provenance(file, prov);
    h5::write_string_attribute(h5::require_group(file, "config"), "json", to_json(cfg).dump());
    h5::write_double_dataset(file, "pressures", cfg.pressures());
    write_statistics(h5::require_group(file, "statistics"), stats);
    const H5::Group sg = h5::require_group(file, "seeds");
    std::vector<std::int64_t> order;
    for (const SeedResult& r : seeds) {
      write_seed(h5::require_group(sg, std::to_string(r.seed)), r);
      order.push_back(static_cast<std::int64_t>(r.seed));
    }
    h5::write_int64_dataset(sg, "order", order);
    h5::close_file(file);
  }
  out.commit();
}

std::vector<SeedResult> read_ensemble_seeds(const std::string& ensemble_file) {
  const H5::H5File file = h5::open_file(ensemble_file);
  const H5::Group sg = h5::open_group(file, "seeds");
  std::vector<SeedResult> seeds;
  for (std::int64_t s : h5::read_int64_dataset(sg, "order")) {
    seeds.push_back(read_seed(h5::open_group(sg, std::to_string(s))));
  }
  return seeds;
}

}  // namespace phigamma
