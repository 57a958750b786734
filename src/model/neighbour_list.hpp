// Verlet list of candidate pair images with a skin, rebuilt only when particles or the box move.
#pragma once

#include <vector>

#include "geometry/pair_images.hpp"
#include "model/packing.hpp"

namespace phigamma {

/// Which search builds the list.
enum class PairSearch {
  automatic,    ///< exhaustive for N <= 64, CGAL broad phase above
  all_pairs,    ///< exhaustive over pairs and images, O(N^2)
  broad_phase,  ///< CGAL box intersection over periodic ghosts, O(N log N)
};

/// Candidate pair images with centre distance < reach_i + reach_j + skin. The list stays exact
/// while twice the largest centre displacement plus the change of the lattice shifts (box changes
/// of up to 1%) stays below the skin
/// (whether two particles can touch depends only on their centres, never on the angles).
class NeighbourList {
 public:
  explicit NeighbourList(double skin = 0.25, PairSearch search = PairSearch::automatic)
      : m_skin(skin), m_search(search) {}

  /// The candidate pair images for p, rebuilt first if p has moved too far or the box changed.
  const std::vector<PairImage>& pairs(const Packing& p);
  /// Force a rebuild on the next call.
  void invalidate() { m_valid = false; }
  int rebuilds() const { return m_rebuilds; }
  double skin() const { return m_skin; }

 private:
  bool is_valid_for(const Packing& p) const;
  double m_skin;
  PairSearch m_search;
  bool m_valid = false;
  int m_rebuilds = 0;
  Box m_box;
  std::vector<Eigen::Vector2d> m_centres;
  std::vector<PairImage> m_pairs;
};

/// Build the pair images of p with a given search and skin (no caching).
std::vector<PairImage> find_pair_images(const Packing& p, double skin, PairSearch search);

}  // namespace phigamma
