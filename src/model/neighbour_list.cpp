// Verlet list bookkeeping.
#include "model/neighbour_list.hpp"

#include <algorithm>
#include <cmath>

namespace phigamma {

std::vector<PairImage> find_pair_images(const Packing& p, double skin, PairSearch search) {
  std::vector<Eigen::Vector2d> centres(p.N());
  Eigen::VectorXd reach(p.N());
  for (int i = 0; i < p.N(); ++i) {
    centres[i] = p.centre(i);
    reach[i] = p.reach(i);
  }
  if (search == PairSearch::automatic) {
    search = p.N() <= 64 ? PairSearch::all_pairs : PairSearch::broad_phase;
  }
  return search == PairSearch::all_pairs ? all_pair_images(p.box, centres, reach, skin)
                                         : broad_phase_pair_images(p.box, centres, reach, skin);
}

bool NeighbourList::is_valid_for(const Packing& p) const {
  if (!m_valid || static_cast<int>(m_centres.size()) != p.N()) return false;
  // The separation of a pair image changes by at most the two centre displacements plus the
  // change of its lattice shift; the list stays exact while that stays below the skin. Box
  // changes (FIRE at fixed pressure moves L at every step) are allowed when small: images up
  // to |m| = 3 are bounded, and a 1% change cannot bring a farther image within reach.
  double shift_change = 0;
  if (p.box.L != m_box.L || p.box.gamma != m_box.gamma) {
    if (std::abs(p.box.L - m_box.L) > 1e-2 * m_box.L || std::abs(p.box.gamma - m_box.gamma) > 1e-2) return false;
    for (int m1 = -3; m1 <= 3; ++m1) {
      for (int m2 = -3; m2 <= 3; ++m2) {
        shift_change = std::max(shift_change, (p.box.shift(m1, m2) - m_box.shift(m1, m2)).norm());
      }
    }
  }
  double disp2 = 0;
  for (int i = 0; i < p.N(); ++i) disp2 = std::max(disp2, (p.centre(i) - m_centres[i]).squaredNorm());
  return 2 * std::sqrt(disp2) + shift_change < m_skin;
}

const std::vector<PairImage>& NeighbourList::pairs(const Packing& p) {
  if (!is_valid_for(p)) {
    m_pairs = find_pair_images(p, m_skin, m_search);
    m_box = p.box;
    m_centres.resize(p.N());
    for (int i = 0; i < p.N(); ++i) m_centres[i] = p.centre(i);
    m_valid = true;
    ++m_rebuilds;
  }
  return m_pairs;
}

}  // namespace phigamma
