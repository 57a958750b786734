// `phigamma eval FILE`: the observables of a packing as JSON on stdout (FORMATS.md).
#include <iostream>

#include "commands.hpp"
#include "io/json_report.hpp"
#include "io/packing_io.hpp"
#include "mechanics/state_summary.hpp"

namespace phigamma::app {

void add_eval(CLI::App& app, const Context&) {
  auto file = std::make_shared<std::string>();
  auto group = std::make_shared<std::string>("/packing");
  CLI::App* c = app.add_subcommand("eval", "Print energy, stresses, forces and contacts of a packing as JSON");
  c->add_option("FILE", *file, "packing file (HDF5)")->required();
  c->add_option("--group", *group, "group holding the packing")->capture_default_str();
  c->callback([file, group]() {
    const Packing p = read_packing_file(*file, *group);
    std::cout << to_json(summarize(p)).dump() << '\n';
  });
}

}  // namespace phigamma::app
