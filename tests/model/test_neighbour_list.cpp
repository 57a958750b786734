// Tests of src/model/neighbour_list.cpp: the cached candidate list stays exact under small box
// changes (FIRE at fixed pressure moves L at every step) and is rebuilt beyond them.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <tuple>

#include "model/affine.hpp"
#include "model/neighbour_list.hpp"
#include "model/terms.hpp"
#include "support/random_states.hpp"

namespace phigamma {
namespace {

/// The terms within `margin` of touching, from the given pairs, as (A, B, a, r in 1e-9): the
/// lattice shift that names an image depends on the cell a particle was wrapped into.
std::set<std::tuple<int, int, int, long>> near_terms(const Packing& p, const std::vector<PairImage>& pairs,
                                                     double margin) {
  std::set<std::tuple<int, int, int, long>> out;
  for (const Term& t : candidate_terms(p, pairs, false, 0.25)) {
    if (t.g.r < t.sigma + margin) out.insert({t.key.A, t.key.B, t.key.a, std::lround(t.g.r * 1e9)});
  }
  return out;
}

TEST(NeighbourList, StaysExactUnderSmallBoxChangesAndRebuildsBeyond) {
  for (double R : {1.0, 2.0}) {
    for (unsigned seed : {1u, 2u, 3u}) {
      SCOPED_TRACE("R = " + std::to_string(R) + ", seed " + std::to_string(seed));
      Packing p = test::random_state(16, R, 0.8, 0.1, seed);
      NeighbourList nl(0.25);
      nl.pairs(p);
      ASSERT_EQ(nl.rebuilds(), 1);
      // Scale the box (and the positions with it) by 0.2 % and shear it by 1e-3: the separations
      // change by less than the skin, so the list must not be rebuilt, and every term within
      // 0.05 of touching in a fresh search must be in it.
      apply_scaling(p, 1.002);
      apply_shear(p, 1e-3);
      const std::vector<PairImage> cached = nl.pairs(p);
      EXPECT_EQ(nl.rebuilds(), 1);
      const auto fresh = near_terms(p, find_pair_images(p, 0.1, PairSearch::all_pairs), 0.05);
      const auto have = near_terms(p, cached, 0.05);
      EXPECT_FALSE(fresh.empty());
      EXPECT_EQ(fresh.size(), have.size());
      EXPECT_TRUE(fresh == have);
      // A 2 % change is beyond what the bound allows: rebuilt.
      apply_scaling(p, 1.02);
      nl.pairs(p);
      EXPECT_EQ(nl.rebuilds(), 2);
    }
  }
}

}  // namespace
}  // namespace phigamma
