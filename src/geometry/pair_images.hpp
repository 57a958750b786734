// Candidate interacting pair images (i, j, lattice shift): all-pairs search and a CGAL broad phase.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "geometry/box.hpp"
#include "geometry/image_shifts.hpp"

namespace phigamma {

/// An interacting pair image: d = r_j - r_i + shift (in the box basis). Convention (MODEL.md
/// section 2): i < j with every shift, or i == j (self image) with shift != 0 and only one of
/// +/- shift (the one with m2 > 0, or m2 == 0 and m1 > 0).
struct PairImage {
  int i = 0;
  int j = 0;
  LatticeShift shift;
  friend bool operator==(const PairImage&, const PairImage&) = default;
  friend auto operator<=>(const PairImage&, const PairImage&) = default;
};

/// All pair images with |d| < reach_i + reach_j + skin, by exhaustive search over pairs and images.
/// reach_k = l_k + sigma_k / 2 is the largest distance from the centre to a point of particle k,
/// so two particles can only touch if |d| < reach_i + reach_j. Sorted. O(N^2): for small N.
std::vector<PairImage> all_pair_images(const Box& box, const std::vector<Eigen::Vector2d>& centres,
                                       const Eigen::VectorXd& reach, double skin);

/// The same set as all_pair_images, found with CGAL's box intersection (Zomorodian-Edelsbrunner)
/// over the particles of the primary cell and their periodic ghosts: O(N log N). Sorted.
std::vector<PairImage> broad_phase_pair_images(const Box& box,
                                               const std::vector<Eigen::Vector2d>& centres,
                                               const Eigen::VectorXd& reach, double skin);

}  // namespace phigamma
