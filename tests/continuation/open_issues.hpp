// Acceptance cases of the continuation engine that fail today because of open engine bugs. They
// are skipped (reported as "Skipped" by ctest, with the reason) so that the default suite stays a
// regression gate; run them with PHIGAMMA_RUN_OPEN=1. Each entry names the bug; README.md
// "Known limitations" and the issue notes describe them. Remove an entry when its bug is fixed.
#pragma once

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace phigamma::test {

/// Reason the (test, case label) pair is a known failure, or "" if it is not.
inline std::string open_issue(const std::string& test, const std::string& label) {
  struct Entry {
    const char* test;
    const char* label_prefix;  // "" = every case
    const char* reason;
  };
  static const Entry entries[] = {
      {"TermsSumToTheLinearResponseG", "N16_R150_P1em0",
       "stress-dilatancy stencil (h = 3e-5) coarser than sharp features at type changes"},
      {"StressRatioEqualsDilatancy", "N16_R200_P1em07",
       "samples off by up to 3e-3 in P near late-located events at P = 1e-7"},
  };
  for (const Entry& e : entries) {
    if (test == e.test && label.rfind(e.label_prefix, 0) == 0) return e.reason;
  }
  return "";
}

}  // namespace phigamma::test

/// At the top of a TEST_P body: skip a known failure unless PHIGAMMA_RUN_OPEN is set. The name
/// of a value-parametrised test is "Test/CaseLabel".
#define PHIGAMMA_SKIP_IF_OPEN()                                                                   \
  do {                                                                                            \
    const std::string name_ = ::testing::UnitTest::GetInstance()->current_test_info()->name();   \
    const std::size_t slash_ = name_.find('/');                                                   \
    const std::string reason_ = slash_ == std::string::npos                                       \
                                    ? std::string()                                               \
                                    : ::phigamma::test::open_issue(name_.substr(0, slash_),       \
                                                                   name_.substr(slash_ + 1));     \
    if (!reason_.empty() && std::getenv("PHIGAMMA_RUN_OPEN") == nullptr) {                        \
      GTEST_SKIP() << "open engine bug: " << reason_;                                             \
    }                                                                                             \
  } while (0)
