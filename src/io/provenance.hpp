// Provenance attributes of output files: build identity, command line, configuration, seed, date.
#pragma once

#include <string>

#include <H5Cpp.h>

namespace phigamma {

/// What produced a file, besides the build identity (which write_provenance adds itself).
struct Provenance {
  std::string command_line;   ///< the full command line, see join_command_line()
  std::string configuration;  ///< the full configuration as JSON text
  long long seed = -1;        ///< seed of the random generator; -1 if none was used
};

/// Write the provenance attributes on obj (normally the root group of the file): strings
/// `program` ("phigamma"), `version`, `git_hash`, `build_type`, `command_line`, `configuration`,
/// `date` (ISO-8601 UTC, now) and int64 `seed`. Existing attributes of those names are replaced.
void write_provenance(const H5::H5Object& obj, const Provenance& prov);

/// The command line as one string that a POSIX shell splits back into the same arguments:
/// arguments with spaces or shell metacharacters (or empty ones) are single-quoted. Accepts
/// main's `char** argv` directly.
std::string join_command_line(int argc, const char* const* argv);

/// The current time as ISO-8601 UTC, e.g. "2024-05-01T12:34:56Z".
std::string utc_now_iso8601();

}  // namespace phigamma
