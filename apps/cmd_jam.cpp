// `phigamma jam`: a packing at a target pressure (or a pressure ladder) from a random seed.
#include <cstdio>
#include <stdexcept>
#include <string>

#include <H5Cpp.h>

#include "commands.hpp"
#include "io/atomic_file.hpp"
#include "io/h5_util.hpp"
#include "io/packing_io.hpp"
#include "io/progress.hpp"
#include "protocols/compression.hpp"
#include "protocols/initial_condition.hpp"

namespace phigamma::app {

void add_jam(CLI::App& app, const Context& ctx) {
  struct Opts {
    int N = 0;
    double R = 1.0, P = 1e-7, P_max = 1e-2, gamma = 0.0, phi0 = 0.005;
    std::uint64_t seed = 1;
    bool ladder = false;
    int ladder_points = 11;
    std::string output;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand("jam", "Compress a random overlap-free state to a target pressure "
                                          "(paper protocol: Delta phi/phi = 2e-3, halve on overshoot)");
  c->add_option("--N", o->N, "number of particles (even, >= 2): N/2 small, N/2 large")->required();
  c->add_option("--R", o->R, "aspect ratio R >= 1 (1 = disks)")->capture_default_str();
  c->add_option("--P", o->P, "target pressure P_t > 0 [epsilon/sigma_s^2] (lowest rung with --ladder)")
      ->capture_default_str();
  c->add_option("--seed", o->seed, "random seed (GSL MT19937)")->capture_default_str();
  c->add_option("--gamma", o->gamma, "Lees-Edwards shear strain of the box")->capture_default_str();
  c->add_option("--phi0", o->phi0, "packing fraction of the dilute random start")->capture_default_str();
  c->add_flag("--ladder", o->ladder, "pressure ladder: log-spaced targets from --P to --P-max");
  c->add_option("--P-max", o->P_max, "highest rung of the ladder")->capture_default_str();
  c->add_option("--ladder-points", o->ladder_points, "rungs of the ladder")->capture_default_str();
  c->add_option("-o,--output", o->output, "output HDF5 file")->required();
  c->callback([o, &ctx]() {
    if (!(o->P > 0)) throw std::invalid_argument("--P must be > 0 (got " + num(o->P) + ")");
    if (!(o->R >= 1)) throw std::invalid_argument("--R must be >= 1 (got " + num(o->R) + ")");
    if (o->N < 2 || o->N % 2) throw std::invalid_argument("--N must be even and >= 2 (got " + std::to_string(o->N) + ")");
    const std::vector<double> targets =
        o->ladder ? log_spaced(o->P, o->P_max, o->ladder_points) : std::vector<double>{o->P};
    const nlohmann::ordered_json config = {
        {"command", "jam"}, {"N", o->N}, {"R", o->R}, {"P", o->P}, {"seed", o->seed},
        {"gamma", o->gamma}, {"phi0", o->phi0}, {"ladder", o->ladder}, {"targets", targets},
        {"dphi_over_phi", CompressionOptions{}.dphi_over_phi},
        {"pressure_tol", CompressionOptions{}.pressure_tol}};
    AtomicOutput out(o->output);  // fails early on an unwritable directory
    InitialConditionOptions ic;
    ic.phi = o->phi0;
    ic.gamma = o->gamma;
    const Packing start = random_initial_condition(o->N, o->R, o->seed, ic);
    Progress progress("jam", static_cast<long>(targets.size()));
    long rung = 0;
    auto observer = [&](long trial, double phi, double P) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "trial %ld phi %.6f P %.3e", trial, phi, P);
      progress.update(rung, buf);
      return true;
    };
    std::vector<CompressionResult> results;
    Packing cur = start;
    for (double P_t : targets) {
      results.push_back(compress_to_pressure(cur, P_t, {}, observer));
      if (!results.back().converged) {
        throw std::runtime_error("compression to P = " + num(P_t) +
                                 " failed: " + results.back().message);
      }
      cur = results.back().packing;
      ++rung;
    }
    progress.finish();
    {
      H5::H5File f = h5::create_file(out.temp_path());
      write_provenance(f, ctx.provenance(config, static_cast<long long>(o->seed)));
      auto write_one = [&](const std::string& path, const CompressionResult& r) {
        H5::Group g = h5::require_group(f, path);
        write_packing(g, r.packing);
        h5::write_double_attribute(g, "P_target", r.target);
        h5::write_double_attribute(g, "P", r.pressure);
        h5::write_double_attribute(g, "max_force", r.max_force);
      };
      write_one("/packing", results.front());
      if (o->ladder) {
        for (size_t k = 0; k < results.size(); ++k) write_one("/ladder/" + std::to_string(k), results[k]);
      }
      h5::close_file(f);
    }
    out.commit();
    for (const auto& r : results) {
      std::fprintf(stderr, "jam: N = %d R = %g seed = %llu: P = %.6e (target %.3e) phi = %.10f, "
                   "max force %.2e, %ld steps, %ld FIRE + %ld Newton iterations%s\n",
                   o->N, o->R, static_cast<unsigned long long>(o->seed), r.pressure, r.target,
                   packing_fraction(r.packing), r.max_force, r.steps, r.fire_iterations, r.newton_iterations,
                   r.rescued_relaxations > 0
                       ? (", " + std::to_string(r.rescued_relaxations) + " finished by trust region").c_str()
                       : "");
    }
  });
}

}  // namespace phigamma::app
