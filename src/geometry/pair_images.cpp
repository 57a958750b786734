// Exhaustive pair-image search for small systems.
#include "geometry/pair_images.hpp"

#include <algorithm>

namespace phigamma {

std::vector<PairImage> all_pair_images(const Box& box, const std::vector<Eigen::Vector2d>& centres,
                                       const Eigen::VectorXd& reach, double skin) {
  std::vector<PairImage> out;
  const int n = static_cast<int>(centres.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      const Eigen::Vector2d d = centres[j] - centres[i];
      for_each_image_shift(box, d, reach[i] + reach[j] + skin, [&](const LatticeShift& t) {
        if (i == j && !(t.m2 > 0 || (t.m2 == 0 && t.m1 > 0))) return;
        out.push_back({i, j, t});
      });
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace phigamma
