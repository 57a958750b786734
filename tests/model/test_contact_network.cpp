// Tests of src/model/contact_network.cpp: contact types and counts, canonical gauge, signature, diff.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numbers>
#include <random>

#include "model/contact_network.hpp"
#include "support/random_states.hpp"

namespace phigamma {
namespace {

using test::fresh_terms;
using test::random_state;

constexpr double kPi = std::numbers::pi;

Eigen::Vector2d unit(double t) { return {std::cos(t), std::sin(t)}; }
Eigen::Vector2d perp(const Eigen::Vector2d& v) { return {-v.y(), v.x()}; }

Network network_of_state(const Packing& p) { return network_of(fresh_terms(p, false)); }

/// A packing of N particles of aspect ratio R in a large box, all parked far apart; the tests then
/// place the two particles they look at.
Packing parked(int N, double R) {
  Packing p = make_bidisperse(N, R, 200.0);
  for (int i = 0; i < N; ++i) p.set_centre(i, {20.0 + 40.0 * i, 150.0});
  return p;
}

TermState term(int A, int B, int a, bool interior, int end, LatticeShift s = {0, 0}) {
  return {{A, B, a, s}, interior, interior ? 0 : end};
}

TEST(ContactCounts, EndEndContactOfCollinearRodsIsOneContact) {
  // Small rod 0 and large rod 1 on one line, the tip of 0 (focus +) 0.3 from the tip of 1 (focus -).
  Packing p = parked(2, 2.0);
  const double theta = 0.3;
  const Eigen::Vector2d c0(10.0, 20.0), u = unit(theta);
  p.set_centre(0, c0);
  p.set_theta(0, theta);
  p.set_centre(1, c0 + (p.half_length[0] + 0.3 + p.half_length[1]) * u);
  p.set_theta(1, theta);
  const Network net = network_of_state(p);
  // Focus - of 1 on the + end of 0 and focus + of 0 on the - end of 1: two coincident clamped terms.
  ASSERT_EQ(net.terms, (std::vector<TermState>{term(0, 1, -1, false, +1), term(1, 0, +1, false, -1)}));
  const auto terms = fresh_terms(p, false);
  EXPECT_NEAR(terms[0].g.r, 0.3, 1e-12);
  EXPECT_NEAR(terms[1].g.r, 0.3, 1e-12);
  const ContactCounts c = count_contacts(net, Shape::circulo_line);
  EXPECT_EQ(c.total, 1);
  EXPECT_EQ(c.end_end, 1);
  EXPECT_EQ(c.end_middle, 0);
  EXPECT_EQ(c.middle_middle, 0);
  EXPECT_EQ(c.constraints, 1);
  const auto contacts = contacts_of(net, Shape::circulo_line);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_TRUE(contacts[0].end_end);
  EXPECT_EQ(contacts[0].terms.size(), 2u);
}

TEST(ContactCounts, TShapedContactIsOneEndMiddleContact) {
  // Focus - of the small rod 1 at 1.1 above the middle of the large rod 0 (sigma_01 = 1.2), rod 1
  // perpendicular: the foci of 0 are sqrt(0.7^2 + 1.1^2) = 1.30 > 1.2 from the end of 1.
  Packing p = parked(2, 2.0);
  const int big = 1, small = 0;
  const double theta = 1.1;
  const Eigen::Vector2d cb(30.0, 40.0);
  p.set_centre(big, cb);
  p.set_theta(big, theta);
  const Eigen::Vector2d e = cb + 0.05 * unit(theta) + 1.1 * perp(unit(theta));
  p.set_theta(small, theta + kPi / 2);
  p.set_centre(small, e + p.half_length[small] * unit(theta + kPi / 2));
  const Network net = network_of_state(p);
  ASSERT_EQ(net.terms, (std::vector<TermState>{term(big, small, -1, true, 0)}));
  const ContactCounts c = count_contacts(net, Shape::circulo_line);
  EXPECT_EQ(c.total, 1);
  EXPECT_EQ(c.end_middle, 1);
  EXPECT_EQ(c.end_end, 0);
  EXPECT_EQ(c.middle_middle, 0);
  EXPECT_EQ(c.constraints, 1);
}

TEST(ContactCounts, ShortRodAlongTheMiddleOfALongOneIsTwoContacts) {
  // MODEL.md 3: a side-by-side contact where both foci of j lie along the middle of i is two
  // contacts. R = 4: l = 1.5 (small j = 0) and 2.1 (large i = 1), parallel at distance 1.1, centred;
  // the foci of i are sqrt(0.6^2 + 1.1^2) = 1.25 > 1.2 from the ends of j.
  Packing p = parked(2, 4.0);
  const double theta = -0.4;
  const Eigen::Vector2d ci(50.0, 50.0);
  p.set_centre(1, ci);
  p.set_theta(1, theta);
  p.set_centre(0, ci + 0.02 * unit(theta) + 1.1 * perp(unit(theta)));
  p.set_theta(0, theta + kPi);  // orientation sign is immaterial
  const Network net = network_of_state(p);
  ASSERT_EQ(net.terms, (std::vector<TermState>{term(1, 0, -1, true, 0), term(1, 0, 1, true, 0)}));
  const ContactCounts c = count_contacts(net, Shape::circulo_line);
  EXPECT_EQ(c.total, 2);
  EXPECT_EQ(c.end_middle, 2);
  EXPECT_EQ(c.middle_middle, 0);
  EXPECT_EQ(c.end_end, 0);
  EXPECT_EQ(c.constraints, 2);
}

TEST(ContactCounts, EqualParallelRodsSideBySide) {
  // Two equal small rods (l = 0.5, sigma = 1), parallel at distance y0 = 0.9, axially offset by x.
  // For equal lengths both foci of each can never be interior at once: with 0 < x < 2l the focus
  // - of 1 is over the middle of 0 and the focus + of 0 over the middle of 1 (two end-middle terms
  // in opposite directions: one middle-middle contact, two constraints); the other two foci are
  // beyond the ends, clamped, at distance sqrt(y0^2 + x^2) from the nearest end.
  auto state = [](double x) {
    Packing p = parked(4, 2.0);
    const double theta = 0.7;
    const Eigen::Vector2d c0(60.0, 70.0);
    p.set_centre(0, c0);
    p.set_theta(0, theta);
    p.set_centre(1, c0 + x * unit(theta) + 0.9 * perp(unit(theta)));
    p.set_theta(1, theta);
    return p;
  };
  {
    // x = 0.6: sqrt(0.81 + 0.36) = 1.08 > 1: only the two interior terms.
    const Network net = network_of_state(state(0.6));
    ASSERT_EQ(net.terms, (std::vector<TermState>{term(0, 1, -1, true, 0), term(1, 0, 1, true, 0)}));
    const ContactCounts c = count_contacts(net, Shape::circulo_line);
    EXPECT_EQ(c.middle_middle, 1);
    EXPECT_EQ(c.end_middle, 0);
    EXPECT_EQ(c.end_end, 0);
    EXPECT_EQ(c.total, 1);
    EXPECT_EQ(c.constraints, 2);
  }
  {
    // x = 0.2: sqrt(0.81 + 0.04) < 1: the focus + of 1 against the + end of 0 and the focus - of 0
    // against the - end of 1 are active too. They are not coincident (each is focus-to-end of two
    // different foci), so each is its own end-end contact.
    const Network net = network_of_state(state(0.2));
    ASSERT_EQ(net.terms, (std::vector<TermState>{term(0, 1, -1, true, 0), term(0, 1, 1, false, 1),
                                                 term(1, 0, -1, false, -1), term(1, 0, 1, true, 0)}));
    const ContactCounts c = count_contacts(net, Shape::circulo_line);
    EXPECT_EQ(c.middle_middle, 1);
    EXPECT_EQ(c.end_end, 2);
    EXPECT_EQ(c.end_middle, 0);
    EXPECT_EQ(c.total, 3);
    EXPECT_EQ(c.constraints, 4);
  }
  {
    // x = 0 exactly, theta = 0 so that s* = +/- l exactly: all four terms clamped (strict test),
    // pairing up into two coincident end-end contacts (focus + with focus +, - with -).
    Packing p = parked(4, 2.0);
    p.set_centre(0, {60.0, 70.0});
    p.set_centre(1, {60.0, 70.9});
    const Network net = network_of_state(p);
    ASSERT_EQ(net.terms.size(), 4u);
    for (const TermState& s : net.terms) EXPECT_FALSE(s.interior);
    const ContactCounts c = count_contacts(net, Shape::circulo_line);
    EXPECT_EQ(c.end_end, 2);
    EXPECT_EQ(c.total, 2);
    EXPECT_EQ(c.constraints, 2);
  }
}

TEST(ContactCounts, DiskContactsCountOnceEach) {
  // A row of three touching disks and one isolated: two contacts.
  Packing p = make_bidisperse(4, 1.0, 100.0);
  p.set_centre(0, {10.0, 10.0});
  p.set_centre(2, {10.0 + 1.1, 10.0});   // sigma_02 = 1.2
  p.set_centre(3, {10.0 + 2.4, 10.0});   // sigma_23 = 1.4
  p.set_centre(1, {50.0, 50.0});
  const Network net = network_of_state(p);
  ASSERT_EQ(net.terms.size(), 2u);
  const ContactCounts c = count_contacts(net, Shape::disk);
  EXPECT_EQ(c.total, 2);
  EXPECT_EQ(c.constraints, 2);
  EXPECT_EQ(c.end_end + c.end_middle + c.middle_middle, 0);
  // Random overlapping disk states (N = 6: several images of one partner): one contact per term.
  for (int N : {6, 16, 64}) {
    const Packing r = random_state(N, 1.0, 0.9, 0.3, 3u);
    const Network n = network_of_state(r);
    ASSERT_FALSE(n.terms.empty());
    const ContactCounts cc = count_contacts(n, Shape::disk);
    EXPECT_EQ(cc.total, static_cast<int>(n.terms.size()));
    EXPECT_EQ(cc.constraints, static_cast<int>(n.terms.size()));
  }
}

TEST(ContactCounts, RandomRodStatesAreConsistent) {
  // Invariants of the counting on generic states: constraints = end_end + end_middle +
  // 2 middle_middle, every term is in exactly one contact, and merged contacts are coincident.
  for (double R : {1.5, 2.0}) {
    for (int N : {6, 16}) {
      for (double gamma : {0.0, 0.9}) {
        const Packing p = random_state(N, R, 0.85, gamma, 17u);
        const auto terms = fresh_terms(p, false);
        const Network net = network_of(terms);
        const ContactCounts c = count_contacts(net, Shape::circulo_line);
        EXPECT_EQ(c.constraints, c.end_end + c.end_middle + 2 * c.middle_middle);
        EXPECT_EQ(c.total, c.end_end + c.end_middle + c.middle_middle);
        const auto contacts = contacts_of(net, Shape::circulo_line);
        size_t n_terms = 0;
        std::map<TermKey, double> r_of;
        for (const Term& t : terms) r_of[t.key] = t.g.r;
        for (const Contact& k : contacts) {
          n_terms += k.terms.size();
          if (k.terms.size() == 2) {
            EXPECT_TRUE(k.end_end);
            EXPECT_NEAR(r_of[k.terms[0].key], r_of[k.terms[1].key], 1e-12);
          }
        }
        EXPECT_EQ(n_terms, net.terms.size());
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------

TEST(CanonicalNetwork, InvariantUnderLatticeShiftsOfParticles) {
  std::mt19937_64 rng(4242);
  std::uniform_int_distribution<int> m(-3, 3);
  int n_cases = 0;
  for (double R : {1.0, 1.5, 2.0}) {
    for (int N : {6, 16}) {
      for (double gamma : {0.0, 0.3, 0.9, 1.7, -2.4}) {
        const Packing p = random_state(N, R, 0.85, gamma, 100u + N);
        Packing wrapped = p, shifted = p;
        for (int i = 0; i < N; ++i) {
          wrapped.set_centre(i, p.box.wrap(p.centre(i)));
          shifted.set_centre(i, p.centre(i) + p.box.shift(m(rng), m(rng)));
        }
        const Network a = canonical_network(network_of_state(wrapped), wrapped);
        const Network b = canonical_network(network_of_state(shifted), shifted);
        const Network c = canonical_network(network_of_state(p), p);
        ASSERT_FALSE(a.terms.empty());
        EXPECT_EQ(a, b) << "R " << R << " N " << N << " gamma " << gamma;
        EXPECT_EQ(a, c);
        EXPECT_EQ(signature(a), signature(b));
        EXPECT_TRUE(diff(a, b).empty());
        // The raw networks do differ (so the test is not trivial) unless no shift touched a contact.
        n_cases += !(network_of_state(shifted) == network_of_state(wrapped));
        // Canonicalisation is idempotent, and keeps the terms (only their shifts change).
        EXPECT_EQ(canonical_network(a, wrapped), a);
        EXPECT_EQ(a.terms.size(), network_of_state(wrapped).terms.size());
        // Canonicalisation keeps the terms sorted and unique.
        EXPECT_TRUE(std::is_sorted(b.terms.begin(), b.terms.end()));
        EXPECT_EQ(std::adjacent_find(b.terms.begin(), b.terms.end()), b.terms.end());
      }
    }
  }
  EXPECT_GT(n_cases, 20);
}

// A global translation (not a lattice shift) moves particles across cell edges, so the
// primary-cell gauge of the translated copy differs: the canonical network must not depend on it,
// also where a pair touches through two images with the same term types (dense small cells).
TEST(CanonicalNetwork, InvariantUnderGlobalTranslations) {
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int n_states = 0, n_gauges_differ = 0;
  for (double R : {1.0, 1.5, 2.0}) {
    for (int N : {6, 16}) {
      for (double gamma : {0.0, 0.3, 0.9}) {
        for (double phi : {0.85, 0.95}) {
          const Packing p = random_state(N, R, phi, gamma, 300u + N + static_cast<unsigned>(100 * phi));
          const Network a = canonical_network(network_of_state(p), p);
          ASSERT_FALSE(a.terms.empty());
          ++n_states;
          for (int k = 0; k < 8; ++k) {
            Packing t = p;
            const Eigen::Vector2d d = u(rng) * p.box.a1() + u(rng) * p.box.shift(0, 1);
            for (int i = 0; i < N; ++i) t.set_centre(i, p.box.wrap(p.centre(i) + d));
            const Network b = canonical_network(network_of_state(t), t);
            n_gauges_differ += !(primary_cell_network(network_of_state(t), t) == primary_cell_network(network_of_state(p), p));
            EXPECT_EQ(signature(a), signature(b)) << "R " << R << " N " << N << " gamma " << gamma << " phi " << phi
                                                  << " translation " << k;
          }
        }
      }
    }
  }
  EXPECT_GT(n_gauges_differ, n_states);  // the translations do change the primary-cell gauge
}

// Regression: a centre exactly on a cell edge used to be wrapped into the neighbouring cell, so
// canonical networks of wrapped and unwrapped copies differed.
TEST(CanonicalNetwork, WrappedAndUnwrappedCopiesAgreeForACentreOnACellEdge) {
  int n_states = 0, n_different = 0;
  for (double gamma : {0.3, 0.5, 0.9, 1.7, -2.4}) {
    for (unsigned seed = 1; seed <= 20; ++seed) {
      Packing p = random_state(6, 1.0, 0.9, gamma, seed);
      // Particle 0 on the left edge (f1 = 0 in exact arithmetic) of a cell two cells away.
      const double f2 = p.box.fractional(p.centre(0)).y();
      p.set_centre(0, p.box.shift(-2, -2) + (f2 - std::floor(f2)) * p.box.a2());
      Packing w = p;
      for (int i = 0; i < p.N(); ++i) w.set_centre(i, p.box.wrap(p.centre(i)));
      const Network a = canonical_network(network_of_state(p), p);
      const Network b = canonical_network(network_of_state(w), w);
      bool touches_0 = false;
      for (const TermState& s : a.terms) touches_0 |= s.key.A == 0 || s.key.B == 0;
      if (!touches_0) continue;
      ++n_states;
      n_different += !(a == b);
    }
  }
  ASSERT_GT(n_states, 50);
  EXPECT_EQ(n_different, 0) << "of " << n_states << " states";
}

TEST(Signature, DocumentedTextForm) {
  Network rods{{term(0, 1, 1, true, 0, {0, 0}), term(1, 0, -1, false, -1, {1, -1}),
                term(2, 2, 1, false, 1, {0, 1})}};
  EXPECT_EQ(signature(rods), "0>1:+:m@0,0;1>0:-:e-@1,-1;2>2:+:e+@0,1");
  Network disks{{TermState{{0, 3, 0, {0, 0}}, false, 1}, TermState{{1, 2, 0, {-2, 1}}, false, 1}}};
  EXPECT_EQ(signature(disks), "0-3@0,0;1-2@-2,1");
  EXPECT_EQ(signature(Network{}), "");
  // Different networks give different signatures.
  Network other = rods;
  other.terms[1].end = 1;
  EXPECT_NE(signature(other), signature(rods));
}

TEST(Diff, ReportsAddedRemovedAndRetypedTerms) {
  const TermState x_mid = term(0, 1, 1, true, 0), x_end = term(0, 1, 1, false, 1);
  const TermState y = term(1, 0, -1, false, -1);
  const TermState z = term(2, 3, 1, true, 0, {1, 0});
  const TermState w = term(3, 2, -1, true, 0, {-1, 0});
  const TermState z_other_end = term(2, 3, 1, false, -1, {1, 0});
  Network before{{x_mid, y, z}}, after{{x_end, z_other_end, w}};
  std::sort(before.terms.begin(), before.terms.end());
  std::sort(after.terms.begin(), after.terms.end());
  const NetworkDiff d = diff(before, after);
  EXPECT_EQ(d.added, (std::vector<TermState>{w}));
  EXPECT_EQ(d.removed, (std::vector<TermState>{y}));
  EXPECT_EQ(d.retyped, (std::vector<TermState>{x_end, z_other_end}));  // the states after
  EXPECT_FALSE(d.empty());
  // Reverse direction.
  const NetworkDiff r = diff(after, before);
  EXPECT_EQ(r.added, (std::vector<TermState>{y}));
  EXPECT_EQ(r.removed, (std::vector<TermState>{w}));
  EXPECT_EQ(r.retyped, (std::vector<TermState>{x_mid, z}));
  // Same key with another image shift is a different term, not a retyping.
  const TermState x_image = term(0, 1, 1, true, 0, {0, 1});
  const NetworkDiff s = diff(Network{{x_mid}}, Network{{x_image}});
  EXPECT_EQ(s.added, (std::vector<TermState>{x_image}));
  EXPECT_EQ(s.removed, (std::vector<TermState>{x_mid}));
  EXPECT_TRUE(s.retyped.empty());
  EXPECT_TRUE(diff(before, before).empty());
  EXPECT_TRUE(diff(Network{}, Network{}).empty());
}

}  // namespace
}  // namespace phigamma
