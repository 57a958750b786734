// Safeguarded Newton bracketing (Numerical Recipes' rtsafe, with closing steps).
#include "analysis/root_bracket.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace phigamma {

std::optional<std::pair<double, double>> newton_bracket(const std::function<ValueRate(double)>& f, double a,
                                                        ValueRate fa, double b, ValueRate fb, double tol,
                                                        int max_evaluations) {
  if ((fa.value > 0) == (fb.value > 0)) return std::nullopt;
  auto has_rate = [](const ValueRate& v) { return std::isfinite(v.rate) && v.rate != 0; };
  // pos: the end with f > 0; neg: the end with f <= 0.
  double pos = fa.value > 0 ? a : b, neg = fa.value > 0 ? b : a;
  ValueRate fpos = fa.value > 0 ? fa : fb, fneg = fa.value > 0 ? fb : fa;
  // Newton goes from the latest evaluation with a rate (a first: the caller's starting point).
  double xr = a;
  ValueRate fr = fa;
  if (!has_rate(fr)) {
    xr = b;
    fr = fb;
  }
  double last_move = std::numeric_limits<double>::infinity();
  // Closing steps: Newton converges from one side, and at the round-off floor of f it no longer
  // converges at all. Then the next evaluation is placed `push` beyond the predicted root (or
  // inside the end it points past), push doubling from tol / 4: the bracket closes in a few
  // evaluations even when f resolves the root only to many times tol.
  double push = 0.25 * tol;
  int pushes = 0;
  constexpr int kMaxPushes = 16;
  for (int k = 0; k < max_evaluations && std::abs(neg - pos) > tol; ++k) {
    const double lo = std::min(pos, neg), hi = std::max(pos, neg), mid = 0.5 * (lo + hi);
    // Where Newton is refused: the secant of the ends if both are true values (a failed evaluation
    // has no rate) and it falls well inside, else the middle.
    double x = mid;
    if (has_rate(fpos) && has_rate(fneg)) {
      const double secant = pos - fpos.value * (neg - pos) / (fneg.value - fpos.value);
      if (std::abs(secant - mid) < 0.4 * (hi - lo)) x = secant;
    }
    const double fallback = x;
    if (has_rate(fr)) {
      double newton = xr - fr.value / fr.rate;
      const double dx = std::abs(newton - xr);
      const bool stalled = dx > 0.5 * last_move;  // not converging (quadratically)
      bool pushed = false;
      if (pushes < kMaxPushes && (dx < push || (stalled && dx < 1e-3 * (hi - lo)))) {
        newton += std::copysign(push, mid - xr);
        pushed = true;
      } else if (pushes < kMaxPushes && !(newton > lo && newton < hi) &&
                 std::max(lo - newton, newton - hi) < 1e-2 * (hi - lo)) {
        const double end = newton <= lo ? lo : hi;  // the root is next to this end
        newton = end + std::copysign(push, mid - end);
        pushed = true;
      }
      if ((pushed || !stalled) && newton > lo && newton < hi) {
        if (pushed) {
          push *= 2;
          ++pushes;
        }
        x = newton;
      }
    }
    last_move = x == fallback ? 0.5 * (hi - lo) : std::abs(x - xr);
    const ValueRate fx = f(x);
    if (fx.value > 0) {
      pos = x;
      fpos = fx;
    } else {
      neg = x;
      fneg = fx;
    }
    if (has_rate(fx)) {
      xr = x;
      fr = fx;
    }
  }
  return std::make_pair(std::min(pos, neg), std::max(pos, neg));
}

}  // namespace phigamma
