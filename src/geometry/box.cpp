// Lees-Edwards box: wrapping points into the primary cell.
#include "geometry/box.hpp"

#include <cmath>

namespace phigamma {

Eigen::Vector2i Box::cell_of(const Eigen::Vector2d& r) const {
  // A point within edge_tolerance below a cell edge belongs to the cell above it: then the
  // round-off of subtracting the lattice vector (~1e-16) can never move wrap(r) out of cell (0, 0),
  // so cell_of(wrap(r)) == (0, 0) holds exactly, which canonical contact networks rely on.
  const Eigen::Vector2d f = fractional(r);
  return {static_cast<int>(std::floor(f.x() + edge_tolerance)),
          static_cast<int>(std::floor(f.y() + edge_tolerance))};
}

Eigen::Vector2d Box::wrap(const Eigen::Vector2d& r) const {
  const Eigen::Vector2i m = cell_of(r);
  return r - shift(m.x(), m.y());
}

}  // namespace phigamma
