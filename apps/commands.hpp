// Registration of the subcommands of the phigamma program.
#pragma once

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "io/provenance.hpp"

namespace phigamma::app {

/// Shared by all subcommands: the command line, for provenance.
struct Context {
  std::string command_line;
  Provenance provenance(const nlohmann::ordered_json& config, long long seed = -1) const {
    return {command_line, config.dump(), seed};
  }
};

/// A number for messages: "%g" (std::to_string prints 1e-7 as "0.000000").
inline std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// Fail early (before a long run) if the directory of an output file does not exist.
inline void require_output_directory(const std::string& path) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir)) {
    throw std::runtime_error("output directory '" + dir.string() + "' does not exist");
  }
}

void add_jam(CLI::App& app, const Context& ctx);
void add_eval(CLI::App& app, const Context& ctx);
void add_relax(CLI::App& app, const Context& ctx);
void add_modulus(CLI::App& app, const Context& ctx);
void add_modes(CLI::App& app, const Context& ctx);
void add_family(CLI::App& app, const Context& ctx);
void add_map(CLI::App& app, const Context& ctx);
void add_ensemble(CLI::App& app, const Context& ctx);

}  // namespace phigamma::app
