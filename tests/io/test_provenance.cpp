// Tests of src/io/provenance: shell quoting of the command line and the provenance attributes.
#include "io/provenance.hpp"

#include <regex>

#include <gtest/gtest.h>

#include "io/h5_util.hpp"
#include "io/scratch.hpp"
#include "version.hpp"

namespace phigamma {
namespace {

TEST(io_Provenance, CommandLineQuotesOnlyWhatTheShellWouldSplit) {
  const char* argv[] = {"phigamma", "jam", "--phi=0.84", "--out", "my run.h5", "it's", "", "a;b"};
  EXPECT_EQ(join_command_line(8, argv),
            "phigamma jam --phi=0.84 --out 'my run.h5' 'it'\\''s' '' 'a;b'");
  EXPECT_EQ(join_command_line(0, argv), "");
}

TEST(io_Provenance, CommandLineAcceptsMainsArgv) {
  char a0[] = "phigamma", a1[] = "two words";
  char* argv[] = {a0, a1};
  EXPECT_EQ(join_command_line(2, argv), "phigamma 'two words'");
}

TEST(io_Provenance, DateIsIso8601Utc) {
  EXPECT_TRUE(std::regex_match(utc_now_iso8601(),
                               std::regex(R"(\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}Z)")))
      << utc_now_iso8601();
}

TEST(io_Provenance, AllAttributesAreWritten) {
  test::ScratchDir dir;
  const H5::H5File file = h5::create_file(dir.file("p.h5"));
  Provenance prov;
  prov.command_line = "phigamma jam --seed 12";
  prov.configuration = R"({"N": 64, "R": 1.2})";
  prov.seed = 1234567890123LL;
  write_provenance(file, prov);
  EXPECT_EQ(h5::read_string_attribute(file, "program"), "phigamma");
  EXPECT_EQ(h5::read_string_attribute(file, "version"), phigamma::version);
  EXPECT_EQ(h5::read_string_attribute(file, "git_hash"), phigamma::git_hash);
  EXPECT_EQ(h5::read_string_attribute(file, "build_type"), phigamma::build_type);
  EXPECT_EQ(h5::read_string_attribute(file, "command_line"), prov.command_line);
  EXPECT_EQ(h5::read_string_attribute(file, "configuration"), prov.configuration);
  EXPECT_EQ(h5::read_int64_attribute(file, "seed"), prov.seed);
  EXPECT_EQ(h5::read_string_attribute(file, "date").size(), 20u);
  EXPECT_FALSE(std::string(phigamma::version).empty());
}

}  // namespace
}  // namespace phigamma
