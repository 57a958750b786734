// Slow tests of src/protocols/compression.cpp (label "slow"): acceptance 5 of issue 2 for N = 64
// circulo-lines and acceptance 6 (isostatic disk packings) for 20 seeds at N = 64.
#include <gtest/gtest.h>

#include "protocols/compression_checks.hpp"

namespace phigamma {
namespace {

TEST(CompressionSlow, N64CirculoLinesReachTheTargetAtLowPressure) {
  test::expect_valid_compression(64, 2.0, 1e-7, 1);
}

TEST(CompressionSlow, N64CirculoLinesReachTheTargetAtHighPressure) {
  test::expect_valid_compression(64, 2.0, 1e-3, 1);
}

TEST(CompressionSlow, DiskPackingsAtLowPressureAreIsostaticN64) { test::expect_disks_isostatic(64, 20); }

}  // namespace
}  // namespace phigamma
