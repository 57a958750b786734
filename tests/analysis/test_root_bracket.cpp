// newton_bracket: brackets the root to the tolerance, in few evaluations where the rate is right,
// and still by bisection where it is wrong or missing.
#include <cmath>

#include <gtest/gtest.h>

#include "analysis/root_bracket.hpp"

using namespace phigamma;

namespace {

struct Counted {
  std::function<ValueRate(double)> f;
  int calls = 0;
  ValueRate operator()(double x) {
    ++calls;
    return f(x);
  }
};

void expect_brackets(const std::optional<std::pair<double, double>>& b, double root, double tol) {
  ASSERT_TRUE(b.has_value());
  EXPECT_LE(b->second - b->first, tol);
  EXPECT_LE(b->first, root);
  EXPECT_GE(b->second, root);
}

}  // namespace

TEST(RootBracket, NewtonWithRatesNeedsFewEvaluations) {
  // cos x - x: root 0.7390851332151607, f > 0 left of it.
  Counted c{[](double x) { return ValueRate{std::cos(x) - x, -std::sin(x) - 1}; }};
  auto f = [&](double x) { return c(x); };
  const double tol = 1e-12;
  const auto b = newton_bracket(f, 0.0, f(0.0), 1.0, f(1.0), tol);
  expect_brackets(b, 0.7390851332151607, tol);
  EXPECT_LE(c.calls, 2 + 6);  // bisection alone would need 40
}

TEST(RootBracket, EitherOrientationAndSign) {
  const double root = 0.3, tol = 1e-12;
  // (x - root) is exact near the root (Sterbenz), so the sign there is too.
  auto rising = [&](double x) { return ValueRate{(x - root) * (2 + x * x), (2 + x * x) + 2 * x * (x - root)}; };
  // a above b, f(a) > 0.
  expect_brackets(newton_bracket(rising, 1.0, rising(1.0), -1.0, rising(-1.0), tol), root, tol);
  // a below b, f(a) <= 0.
  expect_brackets(newton_bracket(rising, -1.0, rising(-1.0), 1.0, rising(1.0), tol), root, tol);
}

TEST(RootBracket, SameSignIsRefused) {
  auto f = [](double x) { return ValueRate{1 + x * x, 2 * x}; };
  EXPECT_FALSE(newton_bracket(f, -1.0, f(-1.0), 1.0, f(1.0), 1e-12).has_value());
}

TEST(RootBracket, WrongOrMissingRatesFallBackToBisection) {
  const double root = 0.123456789, tol = 1e-12;
  // The rate has the wrong sign: every Newton step leaves the bracket.
  auto wrong = [&](double x) { return ValueRate{root - x, 1.0}; };
  expect_brackets(newton_bracket(wrong, 0.0, wrong(0.0), 1.0, wrong(1.0), tol), root, tol);
  // No rate anywhere.
  auto none = [&](double x) { return ValueRate{root - x, std::nan("")}; };
  expect_brackets(newton_bracket(none, 0.0, none(0.0), 1.0, none(1.0), tol), root, tol);
}

TEST(RootBracket, FailedEvaluationsCountAsTheFarSide) {
  // Beyond 0.5 the function has no value (as the corrector past the end of a family): -1, no
  // rate. The root of the smooth part, 0.7, lies beyond, so the bracket closes on 0.5.
  const double tol = 1e-12;
  auto f = [](double x) { return x < 0.5 ? ValueRate{0.7 - x, -1.0} : ValueRate{-1.0, std::nan("")}; };
  expect_brackets(newton_bracket(f, 0.0, f(0.0), 1.0, f(1.0), tol), 0.5, tol);
}
