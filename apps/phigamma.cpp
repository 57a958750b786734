// phigamma: jammed packings of disks and circulo-lines in the (phi, gamma) plane - entry point.
#include <iostream>
#include <stdexcept>

#include "commands.hpp"
#include "io/h5_util.hpp"
#include "version.hpp"

namespace {

/// One line: CLI11 and HDF5 messages can span several.
std::string one_line(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace phigamma;
  h5::silence_errors();
  CLI::App app{"phigamma " + std::string(version) +
               ": jammed packings of bidisperse disks and circulo-lines in the (phi, gamma) plane"};
  app.set_version_flag("--version", std::string(version) + " (" + git_hash + ")");
  app.require_subcommand(1);
  const app::Context ctx{join_command_line(argc, argv)};
  app::add_jam(app, ctx);
  app::add_eval(app, ctx);
  app::add_relax(app, ctx);
  app::add_modulus(app, ctx);
  app::add_modes(app, ctx);
  app::add_family(app, ctx);
  app::add_map(app, ctx);
  app::add_ensemble(app, ctx);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << one_line(e.what()) << '\n';
    return e.get_exit_code() != 0 ? e.get_exit_code() : 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << one_line(e.what()) << '\n';
    return 1;
  }
  return 0;
}
