// Verlet list bookkeeping.
#include "model/neighbour_list.hpp"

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
  if (p.box.L != m_box.L || p.box.gamma != m_box.gamma) return false;
  const double lim2 = 0.25 * m_skin * m_skin;
  for (int i = 0; i < p.N(); ++i) {
    if ((p.centre(i) - m_centres[i]).squaredNorm() >= lim2) return false;
  }
  return true;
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
