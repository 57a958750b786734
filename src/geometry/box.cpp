// Lees-Edwards box: wrapping points into the primary cell.
#include "geometry/box.hpp"

#include <cmath>

namespace phigamma {

Eigen::Vector2i Box::cell_of(const Eigen::Vector2d& r) const {
  const Eigen::Vector2d f = fractional(r);
  return {static_cast<int>(std::floor(f.x())), static_cast<int>(std::floor(f.y()))};
}

Eigen::Vector2d Box::wrap(const Eigen::Vector2d& r) const {
  const Eigen::Vector2i m = cell_of(r);
  Eigen::Vector2d w = r - shift(m.x(), m.y());
  // Round-off can leave a coordinate at exactly 1 after subtraction; fold it back.
  const Eigen::Vector2d f = fractional(w);
  if (f.x() >= 1.0) w -= a1();
  if (f.y() >= 1.0) w -= a2();
  return w;
}

}  // namespace phigamma
