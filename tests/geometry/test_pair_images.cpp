// Tests of src/geometry/pair_images.cpp and broad_phase.cpp: broad phase == all pairs, and all images are needed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "geometry/focus_segment.hpp"
#include "geometry/pair_images.hpp"
#include "model/spring_law.hpp"
#include "support/random_states.hpp"

namespace phigamma {
namespace {

using test::random_state;

struct Inputs {
  std::vector<Eigen::Vector2d> centres;
  Eigen::VectorXd reach;
};

Inputs inputs_of(const Packing& p) {
  Inputs in;
  in.reach.resize(p.N());
  for (int i = 0; i < p.N(); ++i) {
    in.centres.push_back(p.centre(i));
    in.reach[i] = p.reach(i);
  }
  return in;
}

/// Move roughly every other particle by a random lattice vector (positions become unwrapped).
void unwrap_randomly(Packing& p, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> m(-3, 3), coin(0, 1);
  for (int i = 0; i < p.N(); ++i) {
    if (coin(rng)) p.set_centre(i, p.centre(i) + p.box.shift(m(rng), m(rng)));
  }
}

std::string describe(int N, double R, double phi, double gamma, double skin, unsigned seed) {
  return "N=" + std::to_string(N) + " R=" + std::to_string(R) + " phi=" + std::to_string(phi) +
         " gamma=" + std::to_string(gamma) + " skin=" + std::to_string(skin) +
         " seed=" + std::to_string(seed);
}

TEST(PairImages, BroadPhaseEqualsAllPairs) {
  std::mt19937_64 rng(12345);
  int n_cases = 0, n_nonempty = 0, n_with_self = 0, n_with_multi = 0;
  for (int N : {2, 6, 16, 64, 256, 512}) {
    for (double R : {1.0, 1.5, 2.0}) {
      for (double phi : {0.1, 0.5, 0.9}) {
        for (double gamma : {0.0, 0.3, 0.5, 0.9, -0.7, 3.2}) {
          for (double skin : {0.0, 0.3}) {
            // Large N: fewer combinations keep the suite fast; every N sees every gamma.
            if (N >= 256 && (phi == 0.5 || skin == 0.0)) continue;
            const unsigned seed = static_cast<unsigned>(1000 * N + 100 * R + 10 * phi + n_cases);
            Packing p = random_state(N, R, phi, gamma, seed);
            unwrap_randomly(p, rng);
            const Inputs in = inputs_of(p);
            const auto all = all_pair_images(p.box, in.centres, in.reach, skin);
            const auto broad = broad_phase_pair_images(p.box, in.centres, in.reach, skin);
            ASSERT_EQ(broad, all) << describe(N, R, phi, gamma, skin, seed);
            n_nonempty += !all.empty();
            // The convention: i < j, or a self image with the canonical sign of the shift.
            std::map<std::pair<int, int>, int> images_per_pair;
            for (const PairImage& pi : all) {
              ASSERT_LE(pi.i, pi.j);
              if (pi.i == pi.j) {
                ASSERT_TRUE(pi.shift.m2 > 0 || (pi.shift.m2 == 0 && pi.shift.m1 > 0));
              }
              ++images_per_pair[{pi.i, pi.j}];
            }
            bool self = false, multi = false;
            for (const auto& [ij, n] : images_per_pair) {
              self |= ij.first == ij.second;
              multi |= n > 1;
            }
            n_with_self += self;
            n_with_multi += multi;
            ++n_cases;
          }
        }
      }
    }
  }
  EXPECT_GT(n_cases, 400);
  EXPECT_GT(n_nonempty, n_cases - 40);  // only some sparse N = 2, 6 states have no candidate pair
  // The sample really contains the hard cases (self images, several images of one partner).
  EXPECT_GT(n_with_self, 10);
  EXPECT_GT(n_with_multi, 10);
}

TEST(PairImages, BroadPhaseEqualsAllPairsForSkinsLargerThanTheBox) {
  // Many ghosts per particle (the search range grows with the cutoff).
  for (double gamma : {0.0, 0.5, -0.7, 3.2}) {
    for (int N : {2, 6, 16}) {
      for (double R : {1.0, 2.0}) {
        Packing p = random_state(N, R, 0.5, gamma, 3u + N);
        std::mt19937_64 rng(N);
        unwrap_randomly(p, rng);
        const Inputs in = inputs_of(p);
        for (double skin_over_L : {1.0, 3.0}) {
          const double skin = skin_over_L * p.box.L;
          const auto all = all_pair_images(p.box, in.centres, in.reach, skin);
          EXPECT_EQ(broad_phase_pair_images(p.box, in.centres, in.reach, skin), all)
              << "gamma " << gamma << " N " << N << " R " << R << " skin/L " << skin_over_L;
          EXPECT_GT(all.size(), static_cast<size_t>(N));  // every particle sees its own images
        }
      }
    }
  }
}

TEST(PairImages, AllPairsListsEveryPairImageWithinReach) {
  // all_pair_images against an independent brute force over pairs and a wide index range.
  for (double gamma : {0.0, 0.5, -0.7, 3.2}) {
    for (double R : {1.0, 2.0}) {
      Packing p = random_state(6, R, 0.9, gamma, 77u);
      std::mt19937_64 rng(5);
      unwrap_randomly(p, rng);
      const Inputs in = inputs_of(p);
      const double skin = 0.3;
      std::set<PairImage> expected;
      const int M = 30;
      for (int i = 0; i < p.N(); ++i) {
        for (int j = i; j < p.N(); ++j) {
          for (int m1 = -M; m1 <= M; ++m1) {
            for (int m2 = -M; m2 <= M; ++m2) {
              if (i == j && !(m2 > 0 || (m2 == 0 && m1 > 0))) continue;
              const double r = (in.centres[j] - in.centres[i] + p.box.shift(m1, m2)).norm();
              if (r < in.reach[i] + in.reach[j] + skin) expected.insert({i, j, {m1, m2}});
            }
          }
        }
      }
      const auto all = all_pair_images(p.box, in.centres, in.reach, skin);
      EXPECT_EQ(std::vector<PairImage>(expected.begin(), expected.end()), all)
          << "gamma " << gamma << " R " << R;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Minimum image is not enough for N = 6: energy over all images, checked by an independent sum.

/// Energy of one pair image (i, j, d) summed over its terms with the automatic projection.
double pair_image_energy(const Packing& p, int i, int j, const Eigen::Vector2d& d) {
  const SpringLaw law{p.epsilon};
  const double sigma = 0.5 * (p.sigma[i] + p.sigma[j]);
  auto V = [&](double r) { return SpringLaw::is_active(r, sigma) ? law.extended_energy(r, sigma) : 0.0; };
  if (p.shape == Shape::disk) return V(d.norm());
  double u = 0;
  for (int a : {1, -1}) {
    u += V(focus_segment(d, p.theta(i), p.theta(j), p.half_length[i], p.half_length[j], a,
                         Projection::automatic, 0, false).r);
    u += V(focus_segment(-d, p.theta(j), p.theta(i), p.half_length[j], p.half_length[i], a,
                         Projection::automatic, 0, false).r);
  }
  return u;
}

struct BruteForce {
  double energy = 0;
  int max_index = 0;             ///< largest |m1|, |m2| of a contributing image
  bool has_self = false;         ///< a particle touches its own image
  bool has_multi = false;        ///< some pair touches through two or more images
};

/// Sum over all pairs i <= j and all images in a wide index range, independent of image_shifts
/// and of the pair search (self images: one of +/- t).
BruteForce brute_force_energy(const Packing& p, int M) {
  BruteForce b;
  for (int i = 0; i < p.N(); ++i) {
    for (int j = i; j < p.N(); ++j) {
      int n_images = 0;
      for (int m1 = -M; m1 <= M; ++m1) {
        for (int m2 = -M; m2 <= M; ++m2) {
          if (i == j && !(m2 > 0 || (m2 == 0 && m1 > 0))) continue;
          const Eigen::Vector2d d = p.centre(j) - p.centre(i) + p.box.shift(m1, m2);
          const double u = pair_image_energy(p, i, j, d);
          if (u > 0) {
            b.energy += u;
            ++n_images;
            b.max_index = std::max({b.max_index, std::abs(m1), std::abs(m2)});
            b.has_self |= i == j;
          }
        }
      }
      b.has_multi |= i != j && n_images > 1;
    }
  }
  return b;
}

/// Minimum image only: for every pair i < j, the single shortest image; no self images.
double minimum_image_energy(const Packing& p) {
  double u = 0;
  for (int i = 0; i < p.N(); ++i) {
    for (int j = i + 1; j < p.N(); ++j) {
      Eigen::Vector2d best;
      double best_r = 1e300;
      for (int m1 = -8; m1 <= 8; ++m1) {
        for (int m2 = -8; m2 <= 8; ++m2) {
          const Eigen::Vector2d d = p.centre(j) - p.centre(i) + p.box.shift(m1, m2);
          if (d.norm() < best_r) {
            best_r = d.norm();
            best = d;
          }
        }
      }
      u += pair_image_energy(p, i, j, best);
    }
  }
  return u;
}

struct SmallCase {
  double R, phi, gamma;
  bool two_image_pair;  ///< place two large particles half a box apart (see below)
};

TEST(PairImages, SmallBoxesNeedAllImagesAndTheTrueEnergyIsTheBruteForceSum) {
  // N = 6, R = 2 at phi = 0.8: L = 4.45 while two large rods interact up to 2.8 apart, so a pair
  // about half a lattice vector apart interacts through two images. Disks at phi = 0.9: L = 2.78,
  // range 1.4; two images of one partner are both in range only for large-large separations
  // within 0.008 of L/2, which random states essentially never hit, so that pair is placed by hand.
  for (const SmallCase c : {SmallCase{2.0, 0.8, 0.5, false}, SmallCase{2.0, 0.8, 0.9, false},
                            SmallCase{1.0, 0.9, 0.0, true}, SmallCase{1.0, 0.9, 0.5, true}}) {
    int n_wrong = 0, n_self = 0, n_multi = 0;
    for (unsigned seed = 1; seed <= 20; ++seed) {
      Packing p = random_state(6, c.R, c.phi, c.gamma, seed);
      if (c.two_image_pair) {
        // Large disks 3 and 4 at separation (L/2 + 0.003, 0): images at 1.3949 and 1.3889 < 1.4.
        ASSERT_LT(0.5 * p.box.L + 0.003, 1.4);
        p.set_centre(4, p.centre(3) + Eigen::Vector2d(0.5 * p.box.L + 0.003, 0.0));
      }
      std::mt19937_64 rng(seed);
      unwrap_randomly(p, rng);
      const double U = test::fresh_energy(p);
      const double U_broad =
          energy(active_terms(p, find_pair_images(p, 0.0, PairSearch::broad_phase), false));
      const BruteForce b = brute_force_energy(p, 12);
      ASSERT_GT(U, 0.0);
      ASSERT_LT(b.max_index, 11) << "brute-force index range too small";
      EXPECT_NEAR(U, b.energy, 1e-13 * b.energy) << "R " << c.R << " gamma " << c.gamma << " seed " << seed;
      EXPECT_NEAR(U_broad, b.energy, 1e-13 * b.energy);
      const double U_min = minimum_image_energy(p);
      n_wrong += std::abs(U_min - U) > 1e-6 * U;
      n_self += b.has_self;
      n_multi += b.has_multi;
      if (c.two_image_pair) {
        EXPECT_TRUE(b.has_multi);
        EXPECT_LT(U_min, U - 1e-6 * U);  // minimum image misses one of the two contacts
      }
    }
    EXPECT_GE(n_wrong, 1) << "minimum image happened to be right for all seeds: R " << c.R
                          << " gamma " << c.gamma;
    EXPECT_GE(n_self + n_multi, 1) << "R " << c.R << " gamma " << c.gamma;
  }
}

TEST(PairImages, BroadPhaseEqualsAllPairsWithCentresOnCellEdges) {
  // Centres exactly on lattice points and on the edges of cells (fractional coordinate 0 in
  // exact arithmetic), where wrapping is decided by round-off.
  for (double gamma : {0.0, 0.3, 0.5, 0.9, -0.7, 3.2}) {
    for (double R : {1.0, 2.0}) {
      for (int N : {6, 16, 64}) {
        Packing p = random_state(N, R, 0.85, gamma, 8u + N);
        for (int i = 0; i < N; i += 2) {
          const Eigen::Vector2d f = p.box.fractional(p.centre(i));
          const int m1 = i % 5 - 2, m2 = i % 3 - 1;
          Eigen::Vector2d r = p.box.shift(m1, m2);
          if (i % 6 == 2) r += (f.y() - std::floor(f.y())) * p.box.a2();  // left edge
          if (i % 6 == 4) r += (f.x() - std::floor(f.x())) * p.box.a1();  // bottom edge
          p.set_centre(i, r);
        }
        const Inputs in = inputs_of(p);
        for (double skin : {0.0, 0.3}) {
          EXPECT_EQ(broad_phase_pair_images(p.box, in.centres, in.reach, skin),
                    all_pair_images(p.box, in.centres, in.reach, skin))
              << "gamma " << gamma << " R " << R << " N " << N << " skin " << skin;
        }
      }
    }
  }
}

}  // namespace
}  // namespace phigamma
