// Map recipes, map files and resume checkpoints.
#include "io/map_io.hpp"

#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/family_io.hpp"
#include "io/h5_util.hpp"
#include "io/json_config.hpp"
#include "io/packing_io.hpp"

namespace phigamma {
namespace {

void write_packing_rows(const H5::Group& g, const std::vector<Packing>& states, const std::vector<int>& family) {
  // One row per grid gamma; rows without a state (family -1) are NaN.
  int N = 0;
  const Packing* any = nullptr;
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (family[k] >= 0) {
      any = &states[k];
      N = any->N();
      break;
    }
  }
  const int n = static_cast<int>(states.size());
  Eigen::MatrixXd x = Eigen::MatrixXd::Constant(n, N, NAN), y = x, th = x;
  Eigen::VectorXd L = Eigen::VectorXd::Constant(n, NAN);
  for (int k = 0; k < n; ++k) {
    if (family[k] < 0) continue;
    const Packing& p = states[k];
    for (int i = 0; i < N; ++i) {
      x(k, i) = p.q[p.dof_x(i)];
      y(k, i) = p.q[p.dof_y(i)];
      th(k, i) = p.theta(i);
    }
    L[k] = p.box.L;
  }
  h5::write_double_matrix(g, "x", x);
  h5::write_double_matrix(g, "y", y);
  h5::write_double_matrix(g, "theta", th);
  h5::write_double_dataset(g, "L", L);
  if (any != nullptr) {
    h5::write_double_dataset(g, "sigma", any->sigma);
    h5::write_double_dataset(g, "half_length", any->half_length);
    h5::write_int64_attribute(g, "N", N);
    h5::write_string_attribute(g, "shape", to_string(any->shape));
    h5::write_double_attribute(g, "aspect_ratio", any->aspect_ratio);
    h5::write_double_attribute(g, "epsilon", any->epsilon);
  }
}

void write_line_table(const H5::Group& g, const JammingLine& line) {
  h5::write_double_dataset(g, "gamma", line.gamma);
  h5::write_double_dataset(g, "phi", line.phi);
  h5::write_int64_dataset(g, "family", std::vector<std::int64_t>(line.family.begin(), line.family.end()));
  write_packing_rows(g, line.states, line.family);
}

}  // namespace

MapConfig read_map_config(const std::string& path) {
  const JsonConfig j(path, "map config",
                     {"name", "N", "R", "seed", "P0", "gamma_max", "n_gamma", "n_phi", "phi_min", "phi_max",
                      "phi_below", "phi_above", "method", "threads", "comment"});
  MapConfig c;
  c.name = j.get<std::string>("name", c.name);
  c.N = j.get<int>("N", c.N);
  c.R = j.get<double>("R", c.R);
  c.seed = j.get<std::uint64_t>("seed", c.seed);
  c.P0 = j.get<double>("P0", c.P0);
  c.gamma_max = j.get<double>("gamma_max", c.gamma_max);
  c.n_gamma = j.get<int>("n_gamma", c.n_gamma);
  c.n_phi = j.get<int>("n_phi", c.n_phi);
  c.phi_min = j.get<double>("phi_min", c.phi_min);
  c.phi_max = j.get<double>("phi_max", c.phi_max);
  c.phi_below = j.get<double>("phi_below", c.phi_below);
  c.phi_above = j.get<double>("phi_above", c.phi_above);
  c.method = j.get<std::string>("method", c.method);
  c.threads = j.get<int>("threads", c.threads);
  auto bad = [&](const std::string& what) { j.fail(what); };
  if (c.N < 2 || c.N % 2) bad("N must be even and >= 2");
  if (!(c.R >= 1)) bad("R must be >= 1");
  if (!(c.P0 > 0)) bad("P0 must be > 0");
  if (!(c.gamma_max > 0)) bad("gamma_max must be > 0");
  if (c.n_gamma < 2 || c.n_phi < 2) bad("n_gamma and n_phi must be >= 2");
  // Overlapping particles can pass phi = 1 (the R = 2 maps to phi_J + 0.12 reach 1.02).
  if (!std::isnan(c.phi_min) && !(c.phi_min > 0 && c.phi_min < 2)) bad("phi_min must lie in (0, 2)");
  if (!std::isnan(c.phi_max) && !(c.phi_max > 0 && c.phi_max < 2)) bad("phi_max must lie in (0, 2)");
  if (!std::isnan(c.phi_min) && !std::isnan(c.phi_max) && !(c.phi_min < c.phi_max)) bad("need phi_min < phi_max");
  if (!(c.phi_below >= 0) || !(c.phi_above > 0)) bad("phi_below must be >= 0 and phi_above > 0");
  if (c.method != "continuation" && c.method != "brute_force" && c.method != "brute_force_fire") {
    bad("method must be continuation, brute_force or brute_force_fire");
  }
  if (c.threads < 0) bad("threads must be >= 0");
  return c;
}

nlohmann::ordered_json to_json(const MapConfig& c) {
  auto num = [](double v) { return std::isnan(v) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v); };
  return {{"name", c.name}, {"N", c.N}, {"R", c.R}, {"seed", c.seed}, {"P0", c.P0},
          {"gamma_max", c.gamma_max}, {"n_gamma", c.n_gamma}, {"n_phi", c.n_phi},
          {"phi_min", num(c.phi_min)}, {"phi_max", num(c.phi_max)}, {"phi_below", c.phi_below},
          {"phi_above", c.phi_above}, {"method", c.method}};
}

void write_map_file(const std::string& path, const PhiGammaMap& m, const Provenance& prov) {
  AtomicOutput out(path);
  {
    H5::H5File f = h5::create_file(out.temp_path());
    write_provenance(f, prov);
    h5::write_int64_attribute(f, "completed", m.merged.completed ? 1 : 0);
    h5::write_string_attribute(f, "message", m.merged.message);
    h5::write_string_attribute(h5::require_group(f, "config"), "json", to_json(m.config).dump());
    const H5::Group grid = h5::require_group(f, "grid");
    h5::write_double_dataset(grid, "phi", m.phi);
    h5::write_double_dataset(grid, "gamma", m.gamma);
    h5::write_double_matrix(f, "P", m.P);
    h5::write_int64_matrix(f, "family", m.family);
    write_line_table(h5::require_group(f, "jamming_line"), m.line);
    std::vector<char> with_state(m.merged.events.size(), 0);
    for (std::size_t k = 0; k < m.line.path.events.size(); ++k) with_state[k] = 1;  // line events come first
    write_families_and_events(f, m.merged.families, m.merged.events, &with_state);
    std::vector<std::string> messages;
    std::vector<double> P_end;
    for (const MapColumn& c : m.columns) {
      messages.push_back(c.message);
      P_end.push_back(c.P_end());
    }
    const H5::Group cg = h5::require_group(f, "columns");
    h5::write_string_dataset(cg, "message", messages);
    h5::write_double_dataset(cg, "P_end", P_end);
    h5::close_file(f);
  }
  out.commit();
}

std::string line_checkpoint_path(const std::string& dir) { return dir + "/line.h5"; }
std::string column_checkpoint_path(const std::string& dir, int k) { return dir + "/column_" + std::to_string(k) + ".h5"; }

void write_line_checkpoint(const std::string& path, const JammingLine& line, const std::string& config_json) {
  AtomicOutput out(path);
  {
    H5::H5File f = h5::create_file(out.temp_path());
    h5::write_string_attribute(f, "config", config_json);
    h5::write_int64_attribute(f, "completed", line.path.completed ? 1 : 0);
    h5::write_string_attribute(f, "message", line.path.message);
    write_families_and_events(f, line.path.families, line.path.events);
    const H5::Group g = h5::require_group(f, "line");
    h5::write_double_dataset(g, "gamma", line.gamma);
    h5::write_double_dataset(g, "phi", line.phi);
    h5::write_int64_dataset(g, "family", std::vector<std::int64_t>(line.family.begin(), line.family.end()));
    const H5::Group st = h5::require_group(g, "states");
    for (std::size_t k = 0; k < line.states.size(); ++k) {
      if (line.family[k] >= 0) write_packing(h5::require_group(st, std::to_string(k)), line.states[k]);
    }
    h5::close_file(f);
  }
  out.commit();
}

JammingLine read_line_checkpoint(const std::string& path, const std::string& config_json) {
  H5::H5File f = h5::open_file(path);
  if (h5::read_string_attribute(f, "config") != config_json) {
    throw std::runtime_error("checkpoint '" + path + "' was made with another configuration; delete its directory to start afresh");
  }
  JammingLine line;
  line.path.completed = h5::read_int64_attribute(f, "completed") != 0;
  line.path.message = h5::read_string_attribute(f, "message");
  read_families_and_events(f, line.path.families, line.path.events);
  const H5::Group g = h5::open_group(f, "line");
  const Eigen::VectorXd gm = h5::read_double_dataset(g, "gamma"), ph = h5::read_double_dataset(g, "phi");
  line.gamma.assign(gm.data(), gm.data() + gm.size());
  line.phi.assign(ph.data(), ph.data() + ph.size());
  for (std::int64_t v : h5::read_int64_dataset(g, "family")) line.family.push_back(static_cast<int>(v));
  line.states.assign(line.gamma.size(), Packing{});
  const H5::Group st = h5::open_group(g, "states");
  for (std::size_t k = 0; k < line.states.size(); ++k) {
    if (line.family[k] >= 0) line.states[k] = read_packing(h5::open_group(st, std::to_string(k)));
  }
  return line;
}

void write_column_checkpoint(const std::string& path, const MapColumn& c) {
  AtomicOutput out(path);
  {
    H5::H5File f = h5::create_file(out.temp_path());
    h5::write_double_dataset(f, "P", c.P);
    h5::write_string_dataset(f, "signature", c.signature);
    h5::write_string_attribute(f, "message", c.message);
    h5::write_int64_attribute(f, "completed", c.path.completed ? 1 : 0);
    h5::write_string_attribute(f, "path_message", c.path.message);
    h5::write_int64_attribute(f, "steps", c.path.steps);
    h5::write_int64_attribute(f, "rejected_steps", c.path.rejected_steps);
    std::vector<char> with_state;  // compacted columns (see compact_column) keep no event states
    for (const EventRecord& e : c.path.events) with_state.push_back(e.before.N() > 0 ? 1 : 0);
    write_families_and_events(f, c.path.families, c.path.events, &with_state);
    h5::close_file(f);
  }
  out.commit();
}

MapColumn read_column_checkpoint(const std::string& path) {
  H5::H5File f = h5::open_file(path);
  MapColumn c;
  c.P = h5::read_double_dataset(f, "P");
  c.signature = h5::read_string_dataset(f, "signature");
  c.message = h5::read_string_attribute(f, "message");
  c.path.completed = h5::read_int64_attribute(f, "completed") != 0;
  c.path.message = h5::read_string_attribute(f, "path_message");
  c.path.steps = h5::read_int64_attribute(f, "steps");
  c.path.rejected_steps = h5::read_int64_attribute(f, "rejected_steps");
  read_families_and_events(f, c.path.families, c.path.events);
  return c;
}

}  // namespace phigamma
