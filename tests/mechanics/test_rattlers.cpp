// Tests of src/mechanics/rattlers.cpp (MODEL.md section 9): the contact-count rule and its iteration
// on hand-built disk configurations embedded in a rigid triangular lattice, and sliders (circulo-
// lines held only on their flanks, whose axial translation is a zero mode) versus rattlers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "mechanics/modes.hpp"
#include "mechanics/rattlers.hpp"
#include "support/jammed_packings.hpp"
#include "support/random_states.hpp"

namespace phigamma {
namespace {

constexpr int kCols = 7, kRows = 8;
constexpr double kSpacing = 0.96;  // nearest-neighbour distance < sigma = 1: every neighbour overlaps

int site(int row, int col) { return ((row + kRows) % kRows) * kCols + (col + kCols) % kCols; }

/// A slightly compressed triangular lattice of 56 equal disks (sigma = 1) in a periodic square box
/// of side 7 * 0.96: rows 8 apart by L/8 = 0.84, alternate rows offset by half a spacing, so every
/// disk overlaps its six neighbours (distances 0.96 and 0.968). Rigid: no rattlers.
Packing lattice() {
  const double L = kCols * kSpacing;
  Packing p = make_bidisperse(kCols * kRows, 1.0, L);
  p.sigma.setOnes();
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kCols; ++c)
      p.set_centre(site(r, c), {(c + 0.25 + 0.5 * (r % 2)) * kSpacing, (r + 0.5) * L / kRows});
  return p;
}

/// Shrink particle k to sigma = 0.5 and put it where it overlaps only the two lattice disks j1, j2
/// (at distance 0.7 < sigma_kj = 0.75 from both, on the bisector towards its old site).
void shrink_between(Packing& p, int k, int j1, int j2) {
  p.sigma[k] = 0.5;
  const Eigen::Vector2d a = p.centre(j1), b = p.centre(j2), mid = 0.5 * (a + b);
  Eigen::Vector2d towards = p.centre(k) - mid;
  towards.normalize();
  const double half = 0.5 * (b - a).norm();
  p.set_centre(k, mid + std::sqrt(0.7 * 0.7 - half * half) * towards);
}

std::vector<int> contacts(const Packing& p, const std::vector<char>& excluded = {}) {
  const auto terms = test::active_terms_of(p);
  return contacts_per_particle(p, terms, excluded.empty() ? std::vector<char>(p.N(), 0) : excluded);
}

TEST(Rattlers, RigidLatticeHasNone) {
  const Packing p = lattice();
  for (int c : contacts(p)) ASSERT_EQ(c, 6);
  const FloppyParticles f = find_floppy_particles(p, test::active_terms_of(p));
  EXPECT_EQ(f.n_rattlers, 0);
  EXPECT_EQ(f.n_sliders, 0);
  EXPECT_EQ(f.extra_zero_modes, 0);
}

TEST(Rattlers, DiskWithTwoContactsIsARattler) {
  Packing p = lattice();
  const int k = site(2, 3);
  shrink_between(p, k, site(2, 4), site(3, 3));  // right neighbour and upper-right neighbour
  const std::vector<int> n = contacts(p);
  ASSERT_EQ(n[k], 2);
  for (int i = 0; i < p.N(); ++i)
    if (i != k) ASSERT_GE(n[i], 3) << "particle " << i;
  for (bool null_space : {false, true}) {
    RattlerOptions opt;
    opt.use_null_space = null_space;
    const FloppyParticles f = find_floppy_particles(p, test::active_terms_of(p), opt);
    EXPECT_TRUE(f.rattler[k]);
    EXPECT_EQ(f.n_rattlers, 1);
    // Its two contacts are not part of the load-bearing network.
    const auto backbone = backbone_terms(test::active_terms_of(p), f);
    for (const Term& t : backbone) EXPECT_TRUE(t.key.A != k && t.key.B != k);
    EXPECT_EQ(test::active_terms_of(p).size() - backbone.size(), 2u);
  }
}

TEST(Rattlers, CountRuleIsIterated) {
  // Two neighbouring sites shrunk: k1 overlaps two lattice disks and k2 (3 contacts), k2 overlaps
  // only k1. The first pass removes k2; then k1 has 2 contacts left and must go too.
  Packing p = lattice();
  const int k1 = site(2, 3), k2 = site(2, 2);
  shrink_between(p, k1, site(2, 4), site(3, 3));
  p.sigma[k2] = 0.5;
  const Eigen::Vector2d away = (p.centre(k1) - 0.5 * (p.centre(site(2, 4)) + p.centre(site(3, 3)))).normalized();
  p.set_centre(k2, p.centre(k1) + 0.45 * away);  // 0.45 < sigma_12 = 0.5
  const std::vector<int> n = contacts(p);
  ASSERT_EQ(n[k1], 3);
  ASSERT_EQ(n[k2], 1);
  for (int i = 0; i < p.N(); ++i)
    if (i != k1 && i != k2) ASSERT_GE(n[i], 3) << "particle " << i;
  RattlerOptions opt;
  opt.use_null_space = false;  // the count rule alone
  const FloppyParticles f = find_floppy_particles(p, test::active_terms_of(p), opt);
  EXPECT_TRUE(f.rattler[k2]);
  EXPECT_TRUE(f.rattler[k1]);
  EXPECT_EQ(f.n_rattlers, 2);
  std::vector<char> ex(p.N(), 0);
  ex[k2] = 1;
  EXPECT_EQ(contacts(p, ex)[k1], 2);
}

TEST(Rattlers, CirculoLinesWithOneContactAreRattlers) {
  // A T-shaped pair (focus of the small rod on the middle of the large one) far from anything else.
  Packing p = make_bidisperse(4, 2.0, 200.0);
  for (int i = 0; i < 4; ++i) p.set_centre(i, {20.0 + 40.0 * i, 150.0});
  p.set_centre(2, {30, 40});  // large (sigma = 1.4, l = 0.7); sigma_02 = 1.2
  p.set_theta(2, 0.0);
  p.set_theta(0, std::numbers::pi / 2);
  p.set_centre(0, {30.05, 40 + 1.1 + p.half_length[0]});
  const FloppyParticles f = find_floppy_particles(p, test::active_terms_of(p));
  ASSERT_EQ(test::active_terms_of(p).size(), 1u);
  EXPECT_EQ(f.n_rattlers, 4);
  EXPECT_EQ(f.n_sliders, 0);
}

/// Axial translation of circulo-line i (unit vector on x_i, y_i along u_i).
Eigen::VectorXd axial(const Packing& p, int i) {
  Eigen::VectorXd e = Eigen::VectorXd::Zero(p.n_dof());
  e[p.dof_x(i)] = std::cos(p.theta(i));
  e[p.dof_y(i)] = std::sin(p.theta(i));
  return e;
}

// FAILS with the current src/mechanics/rattlers.cpp (see the report of the test session).
// Circulo-line 2 of the N = 6, R = 1.5 packing at P = 1e-4 from seed 10 is held only by two foci
// (of particles 1 and 3) pressing on its flat flanks from opposite sides: a slider (MODEL.md 9).
// Its axial translation e is an exact zero mode of H, but find_floppy_particles tests
// |Z^T e|^2 > 1 - 1e-6 with Z the null space of H + lambda_max T T^T (translations lifted), which
// is orthogonal to the translations; e has weight |T^T e|^2 = 1/N' = 1/6 on them, so
// |Z^T e|^2 = 5/6 and the slider is never found (for any N'; the same holds for the all-dofs-free
// rattler test on Z's rows). It is reported as one "extra" collective zero mode, N_s = 0, and
// isostatic_count turns the slider into a spurious quartic mode (N_q 3 instead of 2; the expected
// N_c is unchanged because N_c^0 is one too large as well).
TEST(Sliders, CirculoLineOnTwoOpposedFlanksIsASliderNotARattler) {
  const CompressionResult& c = test::jammed(6, 1.5, 1e-4, 10);
  ASSERT_TRUE(c.converged) << c.message;
  const Packing& p = c.packing;
  const int i = 2;
  const auto terms = test::active_terms_of(p);
  // The configuration: exactly two terms on i, both foci of other particles on the interior of i,
  // from opposite sides (nu = n . u_i^perp of opposite sign).
  std::vector<const Term*> on_i;
  for (const Term& t : terms)
    if (t.key.A == i || t.key.B == i) on_i.push_back(&t);
  ASSERT_EQ(on_i.size(), 2u);
  double nu[2];
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(on_i[k]->key.A, i);
    ASSERT_TRUE(on_i[k]->g.interior);
    const Eigen::Vector2d up(-std::sin(p.theta(i)), std::cos(p.theta(i)));
    nu[k] = on_i[k]->g.n.dot(up);
  }
  EXPECT_LT(nu[0] * nu[1], 0.0);
  // Axial translation is a zero mode of H; the transverse translation and the rotation are not.
  const Eigen::MatrixXd H = hessian_dense(terms, p.n_dof());
  const double hmax = H.cwiseAbs().maxCoeff();
  EXPECT_LT((H * axial(p, i)).cwiseAbs().maxCoeff(), 1e-12 * hmax);
  Eigen::VectorXd transverse = Eigen::VectorXd::Zero(p.n_dof()), rotation = transverse;
  transverse[p.dof_x(i)] = -std::sin(p.theta(i));
  transverse[p.dof_y(i)] = std::cos(p.theta(i));
  rotation[p.dof_theta(i)] = 1;
  EXPECT_GT(transverse.dot(H * transverse), 1e-3 * hmax);
  EXPECT_GT(rotation.dot(H * rotation), 1e-6 * hmax);
  const FloppyParticles f = find_floppy_particles(p, terms);
  EXPECT_FALSE(f.rattler[i]);
  EXPECT_EQ(f.n_rattlers, 0);
  EXPECT_TRUE(f.slider[i]);
  EXPECT_EQ(f.n_sliders, 1);
  EXPECT_EQ(f.extra_zero_modes, 0);
  // The mode analysis must call that zero mode a slider, and the counting must not take it for a
  // quartic mode: H_s has the same zero mode.
  const ModeAnalysis m = analyse_modes(p, terms);
  int sliders = 0;
  for (ModeKind k : m.kind) sliders += k == ModeKind::slider;
  EXPECT_EQ(sliders, 1);
  EXPECT_EQ(m.count.sliders, 1);
  EXPECT_EQ(m.count.quartic_modes, 2);
  EXPECT_TRUE(m.count.is_isostatic());
}

// FAILS for the same reason (see above): over N = 6, R = 1.5 packings the slider flag must be set
// exactly for the non-rattler circulo-lines whose axial translation is a zero mode of H.
TEST(Sliders, SliderFlagMatchesAxialZeroModes) {
  int axial_zero = 0, flagged = 0, mismatches = 0;
  for (int s = 1; s <= 12; ++s) {
    const CompressionResult& c = test::jammed(6, 1.5, 1e-4, s);
    if (!c.converged) continue;
    const Packing& p = c.packing;
    const auto terms = test::active_terms_of(p);
    const FloppyParticles f = find_floppy_particles(p, terms);
    const Eigen::MatrixXd H = hessian_dense(terms, p.n_dof());
    const double hmax = H.cwiseAbs().maxCoeff();
    for (int i = 0; i < p.N(); ++i) {
      if (f.rattler[i]) continue;
      const bool zero = (H * axial(p, i)).cwiseAbs().maxCoeff() < 1e-12 * hmax;
      axial_zero += zero;
      flagged += f.slider[i];
      mismatches += zero != static_cast<bool>(f.slider[i]);
    }
  }
  std::printf("[ measured ] N=6 R=1.5 P=1e-4 seeds 1-12: %d circulo-lines with an axial zero mode, "
              "%d flagged as sliders\n",
              axial_zero, flagged);
  EXPECT_GT(axial_zero, 0);
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace phigamma
