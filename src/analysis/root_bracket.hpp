// Bracketing a root of a smooth function whose derivative comes with each value.
#pragma once

#include <functional>
#include <optional>
#include <utility>

namespace phigamma {

/// A function value with its derivative; rate is NaN where none is known (then the root finder
/// bisects).
struct ValueRate {
  double value = 0;
  double rate = 0;
};

/// Safeguarded Newton (rtsafe) on the bracket [a, b], where f(a) > 0 >= f(b) or the reverse:
/// a Newton step from the latest evaluation while it stays inside the bracket and at least halves
/// the previous step, a bisection otherwise. Newton converges from one side, so once its step is
/// below tol / 4 the next evaluation is placed tol / 4 beyond the predicted root, which closes the
/// bracket to under tol. Returns the final bracket (lower, upper) with |upper - lower| <= tol, or
/// nothing if f(a) and f(b) have the same sign. fa, fb: f at a and b, already known.
std::optional<std::pair<double, double>> newton_bracket(const std::function<ValueRate(double)>& f, double a,
                                                        ValueRate fa, double b, ValueRate fb, double tol,
                                                        int max_evaluations = 200);

}  // namespace phigamma
