// Tests of src/io/map_io: read_map_config and the range of an explicit phi grid.
#include "io/map_io.hpp"

#include <gtest/gtest.h>

#include "io/scratch.hpp"

namespace phigamma {
namespace {

MapConfig read_with_phi(const test::ScratchDir& dir, const std::string& phi_keys) {
  const std::string path = dir.file("map.json");
  test::write_text(path, R"({"name": "t", "N": 6, "R": 2.0, "n_gamma": 5, "n_phi": 5, )" + phi_keys + "}");
  return read_map_config(path);
}

// Overlapping particles can pass phi = 1: the R = 2 maps to phi_J + 0.12 reach 1.02, and an
// explicit grid must be able to say so.
TEST(io_MapConfig, AcceptsAnExplicitPhiGridAboveOne) {
  const test::ScratchDir dir;
  const MapConfig c = read_with_phi(dir, R"("phi_min": 0.85, "phi_max": 1.03)");
  EXPECT_DOUBLE_EQ(c.phi_min, 0.85);
  EXPECT_DOUBLE_EQ(c.phi_max, 1.03);
}

TEST(io_MapConfig, RejectsAPhiOutsideItsRangeOrInTheWrongOrder) {
  const test::ScratchDir dir;
  EXPECT_NE(test::runtime_error_of([&] { read_with_phi(dir, R"("phi_min": 0.85, "phi_max": 2.5)"); }).find("phi_max"),
            std::string::npos);
  EXPECT_NE(test::runtime_error_of([&] { read_with_phi(dir, R"("phi_min": -0.1, "phi_max": 0.9)"); }).find("phi_min"),
            std::string::npos);
  EXPECT_NE(test::runtime_error_of([&] { read_with_phi(dir, R"("phi_max": 0.0)"); }).find("phi_max"), std::string::npos);
  EXPECT_NE(test::runtime_error_of([&] { read_with_phi(dir, R"("phi_min": 0.9, "phi_max": 0.85)"); }).find("phi_min < phi_max"),
            std::string::npos);
}

// Integer keys take integers only: nlohmann's get<int> truncates 6.5 to 6 and wraps 2^32 + 6.
TEST(io_MapConfig, RejectsANonIntegerOrOutOfRangeIntegerKey) {
  const test::ScratchDir dir;
  auto error_of = [&](const std::string& json) {
    const std::string path = dir.file("map.json");
    test::write_text(path, json);
    return test::runtime_error_of([&] { read_map_config(path); });
  };
  EXPECT_NE(error_of(R"({"N": 6.5})").find("'N' must be an integer"), std::string::npos);
  EXPECT_NE(error_of(R"({"n_phi": "41"})").find("'n_phi' must be an integer"), std::string::npos);
  EXPECT_NE(error_of(R"({"N": 4294967302})").find("'N' is out of range"), std::string::npos);
  EXPECT_NE(error_of(R"({"seed": -3})").find("'seed' is out of range"), std::string::npos);
  EXPECT_NE(error_of(R"({"R": "2"})").find("'R' has the wrong type"), std::string::npos);
  // Each message names the file, as the other config errors do.
  for (const char* json : {R"({"N": 6.5})", R"({"seed": -3})", R"({"R": "2"})"})
    EXPECT_EQ(error_of(json).rfind("map config '" + dir.file("map.json") + "': ", 0), 0u) << error_of(json);
  const std::string path = dir.file("map.json");
  test::write_text(path, R"({"N": 8, "seed": 18446744073709551615, "R": 1})");
  const MapConfig c = read_map_config(path);
  EXPECT_EQ(c.N, 8);
  EXPECT_EQ(c.seed, 18446744073709551615u);
}

}  // namespace
}  // namespace phigamma
