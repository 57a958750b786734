// Leaving a saddle along its unstable mode.
#include "minimize/saddle_step.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "model/neighbour_list.hpp"
#include "model/terms.hpp"

namespace phigamma {
namespace {

constexpr double kReach = 1e-2;  ///< farthest blocking pair looked for [sigma_s]
constexpr double kProbe = 1e-8;  ///< step at which the gaps' rates are read

/// Gaps r - sigma of the pairs within kReach of contact (negative: in contact).
std::map<TermKey, double> gaps(const Packing& p) {
  std::map<TermKey, double> out;
  for (const Term& t : candidate_terms(p, find_pair_images(p, kReach, PairSearch::automatic), false, kReach)) {
    out[t.key] = t.g.r - t.sigma;
  }
  return out;
}

}  // namespace

double lowering_step(const std::function<double(double)>& objective) {
  const double E0 = objective(0.0);
  double best = E0, best_a = std::numeric_limits<double>::quiet_NaN();
  for (double a : {1e-4, 1e-3, 1e-2, 1e-1}) {
    for (double sign : {1.0, -1.0}) {
      const double E = objective(sign * a);
      if (E < best) {
        best = E;
        best_a = sign * a;
      }
    }
  }
  return best_a;
}

double blocking_pair_step(const std::function<Packing(double)>& moved) {
  const std::map<TermKey, double> gap0 = gaps(moved(0.0));
  std::array<double, 2> closing{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for (int side = 0; side < 2; ++side) {
    for (const auto& [key, g1] : gaps(moved(side == 0 ? kProbe : -kProbe))) {
      const auto it = gap0.find(key);
      if (it == gap0.end() || !(it->second > 0)) continue;  // in contact, or not near at a = 0
      const double rate = (g1 - it->second) / kProbe;
      if (rate < 0) closing[side] = std::min(closing[side], it->second / -rate);
    }
  }
  const int side = closing[1] < closing[0] * (1.0 - 1e-6) ? 1 : 0;
  if (!(closing[side] < kReach)) return std::numeric_limits<double>::quiet_NaN();
  return (side == 0 ? 1.5 : -1.5) * closing[side];
}

double saddle_step(const std::function<double(double)>& objective, const std::function<Packing(double)>& moved) {
  const double a = lowering_step(objective);
  return std::isnan(a) ? blocking_pair_step(moved) : a;
}

}  // namespace phigamma
