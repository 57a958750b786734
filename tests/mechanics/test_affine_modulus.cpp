// Tests of the affine shear modulus (issue 3, acceptance 2): the analytic G_affine of
// src/model/affine.cpp equals the central difference of Sigma along the affine path (finite
// apply_shear, no relaxation), and the corrected Appendix formulas of src/mechanics/appendix_modulus.cpp
// give the same number to round-off, on jammed packings and on random overlapping states.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "mechanics/appendix_modulus.hpp"
#include "mechanics/network_margin.hpp"
#include "model/contact_network.hpp"
#include "model/stress.hpp"
#include "support/jammed_packings.hpp"
#include "support/random_states.hpp"

namespace phigamma {
namespace {

using test::fresh_terms;

/// First-order affine distance (in gamma) to the next change of the contact network: the margin of
/// network_margin with no non-affine velocity and no rattlers.
double affine_margin(const Packing& p) {
  LinearResponse none;
  none.nonaffine_velocity = {Eigen::VectorXd::Zero(p.n_dof()), Eigen::VectorXd::Zero(p.n_dof())};
  FloppyParticles f;
  f.rattler.assign(p.N(), 0);
  f.slider.assign(p.N(), 0);
  const auto candidates = candidate_terms(p, find_pair_images(p, 0.0, PairSearch::all_pairs), false);
  return network_margin(p, candidates, f, none, field_shear);
}

struct AffineCheck {
  double G_a = 0, G_fd = 0, G_app = 0, h = 0;
  double rel_fd = 0, rel_app = 0, max_term_rel = 0;
};

/// G_affine three ways on the state p (all active terms, no relaxation).
AffineCheck check_affine(const Packing& p) {
  AffineCheck c;
  const auto terms = fresh_terms(p);
  EXPECT_FALSE(terms.empty());
  const double A = p.box.area();
  c.G_a = affine_derivatives(terms, p.n_dof()).d2U(0, 0) / A;
  // Central differences of Sigma at +/- h, +/- 2h, Richardson-combined (error O(h^4)); h is kept
  // below the network margin so that Sigma is smooth on [-2h, 2h] (checked below).
  c.h = std::min(1e-4, 0.05 * affine_margin(p));
  const Network net0 = network_of(terms);
  double D[2];
  for (int k = 0; k < 2; ++k) {
    const double h = c.h * (k + 1);
    Packing pp = p, pm = p;
    apply_shear(pp, h);
    apply_shear(pm, -h);
    const auto tp = fresh_terms(pp, false), tm = fresh_terms(pm, false);
    EXPECT_EQ(network_of(tp), net0) << "network changed at +" << h;
    EXPECT_EQ(network_of(tm), net0) << "network changed at -" << h;
    D[k] = (shear_stress(tp, pp.box) - shear_stress(tm, pm.box)) / (2 * h);
  }
  c.G_fd = (4 * D[0] - D[1]) / 3;
  c.G_app = appendix_affine_modulus(terms, p.box);
  c.rel_fd = std::abs(c.G_fd - c.G_a) / std::abs(c.G_a);
  c.rel_app = std::abs(c.G_app - c.G_a) / std::abs(c.G_a);
  // Per term, against the analytic path derivatives (MODEL.md 13: <= 5e-14).
  for (const Term& t : terms) {
    const TermPathDerivatives d = term_path_derivatives(t);
    const double analytic = t.d2V * d.r1[0] * d.r1[0] + t.dV * d.r2(0, 0);
    const double scale = std::abs(t.d2V) * d.r1[0] * d.r1[0] + std::abs(t.dV * d.r2(0, 0)) + 1e-300;
    c.max_term_rel = std::max(c.max_term_rel, std::abs(appendix_d2U_dgamma2(t) - analytic) / scale);
  }
  return c;
}

void expect_affine(const Packing& p, const std::string& label) {
  SCOPED_TRACE(label);
  const AffineCheck c = check_affine(p);
  std::printf("[ measured ] G_affine %s: %.8e, h %.1e, FD rel %.1e, Appendix rel %.1e, worst term "
              "%.1e\n",
              label.c_str(), c.G_a, c.h, c.rel_fd, c.rel_app, c.max_term_rel);
  EXPECT_GT(c.h, 1e-10);
  // A shear step h moves a position x by h y, rounded to ~eps |x|: the difference quotient
  // carries a relative round-off ~eps L / h (L the box side), which exceeds 1e-7 when the network
  // margin forces h below ~1e-8 (N = 16, R = 1.5, P = 1e-6: h = 8.4e-10, measured 1.06e-7).
  const double L = std::sqrt(p.box.area());
  EXPECT_LT(c.rel_fd, std::max(1e-7, std::numeric_limits<double>::epsilon() * L / c.h));
  EXPECT_LT(c.rel_app, 1e-12);
  EXPECT_LT(c.max_term_rel, 1e-10);
}

struct JammedCase {
  int N;
  double R;
  double P;
};

class AffineModulusJammed : public ::testing::TestWithParam<JammedCase> {};

TEST_P(AffineModulusJammed, AnalyticEqualsDifferencesAndAppendix) {
  const JammedCase c = GetParam();
  const CompressionResult& r = test::jammed(c.N, c.R, c.P, 1);
  ASSERT_TRUE(r.converged) << r.message;
  expect_affine(r.packing, test::case_label(c.N, c.R, c.P));
  // The backbone value used by LinearResponse agrees with the Appendix on the same terms.
  const auto terms = test::active_terms_of(r.packing);
  const FloppyParticles f = find_floppy_particles(r.packing, terms);
  const LinearResponse lr = linear_response(r.packing, terms, f);
  const double app = appendix_affine_modulus(backbone_terms(terms, f), r.packing.box);
  EXPECT_NEAR(lr.G_affine(), app, 1e-12 * std::abs(app));
}

std::vector<JammedCase> jammed_cases() {
  std::vector<JammedCase> out;
  for (int N : {6, 16})
    for (double R : {1.0, 1.5, 2.0})
      for (double P : {1e-6, 1e-3}) out.push_back({N, R, P});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Acceptance2, AffineModulusJammed, ::testing::ValuesIn(jammed_cases()),
                         [](const ::testing::TestParamInfo<JammedCase>& info) {
                           return test::case_label(info.param.N, info.param.R, info.param.P);
                         });

struct RandomCase {
  int N;
  double R;
  double gamma;
};

class AffineModulusRandom : public ::testing::TestWithParam<RandomCase> {};

TEST_P(AffineModulusRandom, AnalyticEqualsDifferencesAndAppendix) {
  const RandomCase c = GetParam();
  const Packing p = test::random_state(c.N, c.R, 0.85, c.gamma, 53u + c.N);
  expect_affine(p, "random N=" + std::to_string(c.N) + " R=" + std::to_string(c.R) +
                       " gamma=" + std::to_string(c.gamma));
}

std::vector<RandomCase> random_cases() {
  std::vector<RandomCase> out;
  for (int N : {6, 16})
    for (double R : {1.0, 1.5, 2.0})
      for (double g : {0.0, 0.3, 0.9}) out.push_back({N, R, g});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Acceptance2, AffineModulusRandom, ::testing::ValuesIn(random_cases()),
                         [](const ::testing::TestParamInfo<RandomCase>& info) {
                           return "N" + std::to_string(info.param.N) + "_R" +
                                  std::to_string(int(info.param.R * 100)) + "_g" +
                                  std::to_string(int(info.param.gamma * 10));
                         });

}  // namespace
}  // namespace phigamma
