// `phigamma relax FILE -o OUT`: FIRE + Newton at fixed box.
#include <cstdio>
#include <stdexcept>

#include "commands.hpp"
#include "io/packing_io.hpp"
#include "minimize/relax.hpp"
#include "model/crossings.hpp"

namespace phigamma::app {

void add_relax(CLI::App& app, const Context& ctx) {
  struct Opts {
    std::string input, output, group = "/packing";
    double force_tol = 1e-14;
    bool no_newton = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* c = app.add_subcommand("relax", "Minimise the energy at fixed box (FIRE, then Newton)");
  c->add_option("FILE", o->input, "packing file (HDF5)")->required();
  c->add_option("--group", o->group, "group holding the packing")->capture_default_str();
  c->add_option("-o,--output", o->output, "output packing file")->required();
  c->add_option("--force-tol", o->force_tol, "FIRE stopping rule, max |force| [epsilon/sigma_s]")
      ->capture_default_str();
  c->add_flag("--no-newton", o->no_newton, "FIRE only");
  c->callback([o, &ctx]() {
    Packing p = read_packing_file(o->input, o->group);
    RelaxOptions ro;
    ro.fire.force_tol = o->force_tol;
    ro.use_newton = !o->no_newton;
    const RelaxResult r = relax(p, ro);
    if (!r.converged) throw std::runtime_error("relaxation did not converge: " + r.message);
    if (has_crossed_segments(p)) {
      throw std::runtime_error("relaxed packing has crossed segments (spurious minimum); not written");
    }
    const nlohmann::ordered_json config = {{"command", "relax"}, {"input", o->input}, {"group", o->group},
                                           {"force_tol", o->force_tol}, {"newton", !o->no_newton}};
    write_packing_file(o->output, p, ctx.provenance(config));
    std::fprintf(stderr, "relax: U = %.6e, max force %.2e, %ld FIRE + %d Newton iterations\n", r.energy,
                 r.max_force, r.fire_iterations, r.newton_iterations);
  });
}

}  // namespace phigamma::app
