// `phigamma map CONFIG`: the P(phi, gamma) map of one packing history (issue 5), resumable.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "commands.hpp"
#include "io/map_io.hpp"
#include "io/progress.hpp"

namespace phigamma::app {
namespace {

void print_summary(const PhiGammaMap& m) {
  std::map<int, bool> on_line;
  for (int f : m.line.family) {
    if (f >= 0) on_line[f] = true;
  }
  int up = 0, down = 0, undetermined = 0;
  for (const auto& [f, _] : on_line) {
    const std::string& k = m.merged.families[f].klass;
    (k == "upward" ? up : k == "downward" ? down : undetermined)++;
  }
  const int n = static_cast<int>(on_line.size());
  int point = 0, jump = 0;
  for (const EventRecord& e : m.line.path.events) (e.point ? point : jump)++;
  int cpoint = 0, cjump = 0;
  double sum = 0;
  int n_end = 0, n_survive = 0;
  for (const MapColumn& c : m.columns) {
    for (const EventRecord& e : c.path.events) (e.point ? cpoint : cjump)++;
    if (std::isfinite(c.P_end())) {
      sum += c.P_end();
      ++n_end;
    } else if (c.message.empty()) {
      ++n_survive;
    }
  }
  std::printf("map %s: N = %d, R = %g, seed %llu, %d x %d grid (gamma x phi)\n", m.config.name.c_str(), m.config.N,
              m.config.R, static_cast<unsigned long long>(m.config.seed), static_cast<int>(m.gamma.size()),
              static_cast<int>(m.phi.size()));
  std::printf("  jamming line at P0 = %g: %d families (%.0f%% upward, %.0f%% downward, %d undetermined), "
              "%d point and %d jump changes\n",
              m.config.P0, n, n ? 100.0 * up / n : 0.0, n ? 100.0 * down / n : 0.0, undetermined, point, jump);
  std::printf("  compression columns: %d point and %d jump changes; %zu distinct networks in the map\n", cpoint,
              cjump, m.merged.families.size());
  if (n_end > 0) {
    std::printf("  lowest-pressure families: mean P_end = %.4e over %d columns (%d survive to phi_max)\n", sum / n_end,
                n_end, n_survive);
  }
  if (!m.merged.completed) std::printf("  incomplete: %s\n", m.merged.message.c_str());
}

}  // namespace

void add_map(CLI::App& app, const Context& ctx) {
  struct Opts {
    std::string config, output, method;
    int threads = -1;
    bool fresh = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand("map", "P(phi, gamma) map: jamming line at P0, then compression at every grid gamma");
  c->add_option("CONFIG", o->config, "map recipe (JSON, e.g. maps/n6_circulo_R2.json)")->required();
  c->add_option("-o,--output", o->output, "map file (default: CONFIG with .h5)");
  c->add_option("--method", o->method,
                 "continuation (default), brute_force (affine step + FIRE + Newton at every point) or "
                 "brute_force_fire (affine step + FIRE alone, the paper's way)")
      ->check(CLI::IsMember({"continuation", "brute_force", "brute_force_fire"}));
  c->add_option("--threads", o->threads, "columns computed in parallel (default: the config's, 0 = all cores)");
  c->add_flag("--fresh", o->fresh, "ignore and remove an existing checkpoint instead of resuming");
  c->callback([o, &ctx]() {
    MapConfig cfg = read_map_config(o->config);
    if (!o->method.empty()) cfg.method = o->method;
    if (o->threads >= 0) cfg.threads = o->threads;
    std::string out = o->output;
    if (out.empty()) out = std::filesystem::path(o->config).replace_extension(".h5").string();
    if (cfg.method != "continuation" && o->output.empty()) {
      out = std::filesystem::path(out).replace_extension("").string() + "_" + cfg.method + ".h5";
    }
    require_output_directory(out);
    const std::string dir = out + ".partial";
    const std::string config_json = to_json(cfg).dump();
    if (o->fresh) std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);

    const Eigen::VectorXd gamma = Eigen::VectorXd::LinSpaced(cfg.n_gamma, 0.0, cfg.gamma_max);
    JammingLine line;
    if (std::filesystem::exists(line_checkpoint_path(dir))) {
      line = read_line_checkpoint(line_checkpoint_path(dir), config_json);
      std::fprintf(stderr, "map: resuming from %s\n", dir.c_str());
    } else {
      Progress bar("jamming line", 1000);
      line = trace_jamming_line(cfg, gamma, [&](double g, int events) {
        bar.update(static_cast<long>(1000 * g / cfg.gamma_max), std::to_string(events) + " events");
        return true;
      });
      bar.finish(std::to_string(line.path.events.size()) + " events");
      write_line_checkpoint(line_checkpoint_path(dir), line, config_json);
    }
    const Eigen::VectorXd phi = phi_grid(cfg, line);
    std::vector<MapColumn> columns(cfg.n_gamma);
    std::vector<char> todo(cfg.n_gamma, 1);
    long done = 0;
    for (int k = 0; k < cfg.n_gamma; ++k) {
      if (std::filesystem::exists(column_checkpoint_path(dir, k))) {
        columns[k] = read_column_checkpoint(column_checkpoint_path(dir, k));
        todo[k] = 0;
        ++done;
      }
    }
    Progress bar(cfg.method == "continuation" ? "columns" : "brute force", cfg.n_gamma);
    long events = 0;
    compute_columns(cfg, line, phi, todo, [&](int k, MapColumn&& col) {
      compact_column(col);  // what the map keeps; a resumed column then holds the same
      write_column_checkpoint(column_checkpoint_path(dir, k), col);
      events += static_cast<long>(col.path.events.size());
      columns[k] = std::move(col);
      bar.update(++done, std::to_string(events) + " events");
      return true;
    });
    bar.finish();
    const PhiGammaMap m = assemble_map(cfg, phi, gamma, std::move(line), std::move(columns));
    nlohmann::ordered_json config = to_json(cfg);
    config["command"] = "map";
    config["recipe"] = o->config;
    write_map_file(out, m, ctx.provenance(config, static_cast<long long>(cfg.seed)));
    std::filesystem::remove_all(dir);
    print_summary(m);
    std::printf("  written: %s\n", out.c_str());
  });
}

}  // namespace phigamma::app
