// follow_compression: a fixed-gamma compression through unjamming jumps.
#include <gtest/gtest.h>

#include <algorithm>

#include "continuation/compression_path.hpp"
#include "continuation/continuation_checks.hpp"
#include "support/stored_states.hpp"

namespace phigamma {
namespace {

// N = 6, R = 2 map of seed 5 (41 x 101 grid), column gamma = 0.45: the jamming-line state. At phi =
// 0.856712 (P = 2.6e-4) a contact opens and the packing unjams. Compressed again to P_0 = 1e-7
// without the soft-mode slides, FIRE stalls for its 2e6 iterations near phi = 0.857322 and the
// column used to stop there; with them the second try re-jams it.
Packing rejam_stall_state() {
  return test::stored_circulo_lines(
      2.0, 0x1.13700823b4f49p+2, 0x1.ccccccccccccdp-2,
      {0x1.29f99d7acd3edp+0, -0x1.51543aae5ec0fp-4, 0x1.8f6aad25e83f1p+1, 0x1.1bb2368eaf4aep+2,
       0x1.8ca21b93887f1p-1, 0x1.3b724d49d90a7p-1, 0x1.36ed0eae9b506p+2, 0x1.e913fefe0abf5p+1,
       0x1.b4b10dccc4b67p-2, 0x1.33fafc5e8dc17p+1, 0x1.8494724f56d1cp+1, -0x1.5a827890d67e2p-6,
       0x1.0ac52dd884269p+2, 0x1.0764d3e9415d7p+1, 0x1.3b7258244318cp-1, 0x1.0abecd1c62ac8p+1,
       0x1.2b79b408b1977p+0, 0x1.2fc9d8ff7006ap+1});
}

TEST(CompressionPath, ARejammingThatStallsInFireIsTriedAgainWithTheSlides) {
  EngineOptions o = test::path_options(PathKind::gamma, 0.0, 0.86, {}, SampleDetail::basic);
  o.family_curvature = false;
  const PathResult r = follow_compression(rejam_stall_state(), o, 1e-7);
  ASSERT_TRUE(r.completed) << r.message;
  const auto unjam = std::find_if(r.events.begin(), r.events.end(), [](const EventRecord& e) { return e.family_after < 0; });
  ASSERT_NE(unjam, r.events.end()) << "the test is about the unjamming at phi = 0.856712";
  EXPECT_NEAR(unjam->phi, 0.856712, 1e-6);
  // Jammed again and followed on: a family after the unjammed gap, starting above P_0's phi_J.
  ASSERT_GE(r.families.size(), 2u);
  const FamilyRecord& last = r.families.back();
  EXPECT_GT(last.phi_min, 0.8573);
  EXPECT_NEAR(last.phi_max, 0.86, 1e-12);
  EXPECT_GT(last.P_max, 1e-7);
}

}  // namespace
}  // namespace phigamma
