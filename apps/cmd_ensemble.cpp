// `phigamma ensemble CONFIG`: many seeds compressed from P0 to P_max with the continuation engine
// (issue 6), on threads and MPI ranks, one atomic file per finished seed (resume), then the
// ensemble statistics in one file.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "commands.hpp"
#include "io/ensemble_io.hpp"
#include "io/progress.hpp"
#include "mpi_world.hpp"
#include "util/task_pool.hpp"

namespace phigamma::app {
namespace {

void print_summary(const EnsembleConfig& cfg, const EnsembleStatistics& s, const std::string& out) {
  std::printf("ensemble %s: N = %d, R = %g, %d seeds (%d started, %d reached P_max = %g)\n", cfg.name.c_str(), cfg.N,
              cfg.R, s.seeds, s.started, s.completed, cfg.P_max);
  std::printf("  %zu families with G = G0 + eta P fits: eta > 0 in %.1f%%, eta' > 0 in %.1f%%\n",
              s.families.eta.size(), 100 * s.frac_eta_positive, 100 * s.frac_eta_nonaffine_positive);
  std::printf("  <G0> = %.4e +- %.1e over %d seeds; %zu network changes, jump fraction %.3f in %g < P < %g (%d)\n",
              s.G0, s.G0_err, s.n_G0, s.events.P.size(), s.jump_fraction, s.window_lo, s.window_hi, s.window_events);
  for (const ScalingFit* f : {&s.fit, &s.fit_c0}) {
    const bool full = f == &s.fit;
    if (!f->valid) {
      std::printf("  fit %s: not valid (%s)\n", full ? "G0 + b P^chi / (1 + c P^(chi - beta))" : "G0 + b P^chi",
                  f->message.empty() ? "too few pressures with data" : f->message.c_str());
    } else if (full) {
      std::printf("  fit G0 + b P^chi / (1 + c P^(chi - beta)): G0 %.4e +- %.1e, chi %.3f +- %.3f, beta %.3f +- %.3f\n",
                  f->G0, f->G0_err, f->chi, f->chi_err, f->beta, f->beta_err);
    } else {
      std::printf("  fit G0 + b P^chi: G0 %.4e +- %.1e, chi %.3f +- %.3f\n", f->G0, f->G0_err, f->chi, f->chi_err);
    }
  }
  std::printf("  written: %s\n", out.c_str());
}

/// Remove what a killed run left behind: temporary files of seed files never committed.
void remove_stale_temporaries(const std::string& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().filename().string().find(".h5.tmp.") != std::string::npos) std::filesystem::remove(e.path());
  }
}

void run(const std::string& config_path, std::string out, int threads, bool fresh, const Context& ctx,
         const MpiWorld& world) {
  EnsembleConfig cfg = read_ensemble_config(config_path);
  if (threads >= 0) cfg.threads = threads;
  // Under MPI a rank runs one seed at a time unless told otherwise: mpirun starts one rank per
  // core, and every rank taking all cores would oversubscribe them.
  if (world.size() > 1 && cfg.threads == 0) cfg.threads = 1;
  if (out.empty()) out = std::filesystem::path(config_path).replace_extension(".h5").string();
  require_output_directory(out);
  const std::string dir = out + ".seeds";
  const std::string key = seed_physics_key(cfg);
  if (world.root()) {
    if (fresh) std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    remove_stale_temporaries(dir);
  }
  world.barrier();
  // Seed i belongs to rank i mod size: a fixed split, whatever has already been done.
  const std::vector<std::uint64_t> all = cfg.seeds();
  std::vector<std::uint64_t> mine;
  long resumed = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (static_cast<int>(i % world.size()) != world.rank()) continue;
    const std::string path = seed_file_path(dir, all[i]);
    if (std::filesystem::exists(path)) {
      read_seed_file(path, key);  // refuses a file of another configuration
      ++resumed;
    } else {
      mine.push_back(all[i]);
    }
  }
  resumed = world.sum(resumed);
  if (world.root() && resumed > 0) std::fprintf(stderr, "ensemble: resuming, %ld of %zu seeds done\n", resumed, all.size());
  const nlohmann::ordered_json config = to_json(cfg);
  Progress bar(world.size() > 1 ? "seeds (rank 0)" : "seeds", static_cast<long>(mine.size()));
  long done = 0, events = 0;
  run_tasks(
      mine, cfg.threads, [&](std::uint64_t seed) { return run_seed(cfg, seed); },
      [&](std::uint64_t seed, SeedResult&& r) {
        write_seed_file(seed_file_path(dir, seed), r, key, ctx.provenance(config, static_cast<long long>(seed)));
        events += static_cast<long>(r.path.events.size());
        if (world.root()) bar.update(++done, std::to_string(events) + " events");
        return true;
      });
  if (world.root()) bar.finish(std::to_string(events) + " events");
  world.barrier();
  if (!world.root()) return;
  std::vector<SeedResult> seeds;
  for (std::uint64_t s : all) seeds.push_back(read_seed_file(seed_file_path(dir, s), key));
  const EnsembleStatistics stats = ensemble_statistics(seeds, cfg.pressures());
  nlohmann::ordered_json prov = config;
  prov["command"] = "ensemble";
  prov["recipe"] = config_path;
  prov["ranks"] = world.size();
  write_ensemble_file(out, cfg, seeds, stats, ctx.provenance(prov));
  print_summary(cfg, stats, out);
}

}  // namespace

void add_ensemble(CLI::App& app, const Context& ctx) {
  struct Opts {
    std::string config, output;
    int threads = -1;
    bool fresh = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand(
      "ensemble", "Many seeds: jam at P0, compress to P_max with the continuation engine, ensemble statistics "
                  "(threads; MPI under mpirun)");
  c->add_option("CONFIG", o->config, "ensemble recipe (JSON)")->required();
  c->add_option("-o,--output", o->output, "ensemble file (default: CONFIG with .h5); seeds go to OUTPUT.seeds/");
  c->add_option("--threads", o->threads, "seeds computed in parallel per process (default: the config's; 0 = all cores, or 1 per MPI rank)");
  c->add_flag("--fresh", o->fresh, "remove the finished seeds of an earlier run instead of resuming");
  c->callback([o, &ctx]() {
    const MpiWorld world;
    try {
      run(o->config, o->output, o->threads, o->fresh, ctx, world);
    } catch (const std::exception& e) {
      if (world.size() > 1) world.abort(e.what());
      throw;
    }
  });
}

}  // namespace phigamma::app
