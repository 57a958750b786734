// `phigamma modulus FILE`: shear modulus three ways, bulk modulus and counting, as JSON.
#include <iostream>

#include "commands.hpp"
#include "io/json_report.hpp"
#include "io/packing_io.hpp"
#include "mechanics/modulus_report.hpp"
#include "mechanics/strain_steps.hpp"

namespace phigamma::app {

void add_modulus(CLI::App& app, const Context&) {
  auto file = std::make_shared<std::string>();
  auto group = std::make_shared<std::string>("/packing");
  auto step = std::make_shared<double>(StepOptions{}.delta);
  CLI::App* c = app.add_subcommand("modulus", "Shear modulus (Hessian, strain steps, affine), bulk "
                                              "modulus and isostatic counting as JSON");
  c->add_option("FILE", *file, "force-balanced packing file (HDF5)")->required();
  c->add_option("--group", *group, "group holding the packing")->capture_default_str();
  c->add_option("--step", *step, "largest strain step for G_numeric (smaller near contact changes)")
      ->capture_default_str();
  c->callback([file, group, step]() {
    const Packing p = read_packing_file(*file, *group);
    StepOptions so;
    so.delta = *step;
    const ModulusReport r = modulus_report(p, so);
    std::cout << to_json(r, r.numeric_step).dump() << '\n';
  });
}

}  // namespace phigamma::app
