// Provenance attributes of output files: build identity, command line, configuration, seed, date.
#include "io/provenance.hpp"

#include <chrono>
#include <ctime>

#include "io/h5_util.hpp"
#include "version.hpp"

namespace phigamma {

namespace {

/// True if the shell would take s as one literal word.
bool is_shell_safe(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      std::string("_-+=.,/:@%").find(c) != std::string::npos;
    if (!safe) return false;
  }
  return true;
}

/// 'it'\''s' : single quotes protect everything except a single quote itself.
std::string shell_quote(const std::string& s) {
  if (is_shell_safe(s)) return s;
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace

std::string utc_now_iso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string join_command_line(int argc, const char* const* argv) {
  std::string out;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) out += ' ';
    out += shell_quote(argv[i] ? argv[i] : "");
  }
  return out;
}

void write_provenance(const H5::H5Object& obj, const Provenance& prov) {
  h5::write_string_attribute(obj, "program", "phigamma");
  h5::write_string_attribute(obj, "version", phigamma::version);
  h5::write_string_attribute(obj, "git_hash", phigamma::git_hash);
  h5::write_string_attribute(obj, "build_type", phigamma::build_type);
  h5::write_string_attribute(obj, "command_line", prov.command_line);
  h5::write_string_attribute(obj, "configuration", prov.configuration);
  h5::write_string_attribute(obj, "date", utc_now_iso8601());
  h5::write_int64_attribute(obj, "seed", prov.seed);
}

}  // namespace phigamma
