// Tests of the sparse path of src/continuation/frozen_network.cpp (and of the sparse branches of
// linear_response and find_floppy_particles it relies on): forced onto small packings, where the
// dense path is the reference, every tangent, stability value, corrector solution, modulus and
// followed path equals the dense one to round-off.
#include <gtest/gtest.h>

#include <cmath>

#include "continuation/continuation_checks.hpp"
#include "continuation/engine.hpp"
#include "continuation/frozen_network.hpp"
#include "mechanics/linear_response.hpp"
#include "support/jammed_packings.hpp"
#include "util/sparse_eigen.hpp"

namespace phigamma {
namespace {

using Case = test::PackingCase;

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

class SparsePathCase : public ::testing::TestWithParam<Case> {};
class SparseFollowCase : public ::testing::TestWithParam<Case> {};

TEST_P(SparsePathCase, FloppyParticlesAndLinearResponseEqualDense) {
  const Case c = GetParam();
  const CompressionResult& j = test::jammed(c.N, c.R, c.P, c.seed);
  ASSERT_TRUE(j.converged) << j.message;
  const std::vector<Term> terms = test::active_terms_of(j.packing);
  RattlerOptions dense, sparse;
  dense.linear_algebra = LinearAlgebra::dense;
  sparse.linear_algebra = LinearAlgebra::sparse;
  const FloppyParticles fd = find_floppy_particles(j.packing, terms, dense);
  const FloppyParticles fs = find_floppy_particles(j.packing, terms, sparse);
  EXPECT_EQ(fd.rattler, fs.rattler);
  EXPECT_EQ(fd.slider, fs.slider);
  EXPECT_EQ(fd.extra_zero_modes, fs.extra_zero_modes);
  LinearResponseOptions ld, ls;
  ld.linear_algebra = LinearAlgebra::dense;
  ls.linear_algebra = LinearAlgebra::sparse;
  const LinearResponse a = linear_response(j.packing, terms, fd, ld), b = linear_response(j.packing, terms, fd, ls);
  EXPECT_LT(rel(b.G(), a.G()), 1e-9);
  EXPECT_LT(rel(b.G_nonaffine(), a.G_nonaffine()), 1e-9);
  EXPECT_LT(rel(b.bulk_modulus(), a.bulk_modulus()), 1e-9);
  EXPECT_LT(rel(b.dphi_dgamma_P(), a.dphi_dgamma_P()), 1e-8);
  EXPECT_LT(std::abs(b.min_eigenvalue - a.min_eigenvalue), 1e-9 * a.min_eigenvalue + 1e-14);
  EXPECT_EQ(b.dropped_modes, a.dropped_modes);
}

TEST_P(SparsePathCase, TangentStabilityAndCorrectorEqualDense) {
  const Case c = GetParam();
  const CompressionResult& j = test::jammed(c.N, c.R, c.P, c.seed);
  ASSERT_TRUE(j.converged) << j.message;
  const FrozenNetwork fd = FrozenNetwork::of_state(j.packing, FrozenNetwork::kForceFreeOverlap, LinearAlgebra::dense);
  const FrozenNetwork fs = FrozenNetwork::of_state(j.packing, FrozenNetwork::kForceFreeOverlap, LinearAlgebra::sparse);
  ASSERT_FALSE(fd.is_sparse());
  ASSERT_TRUE(fs.is_sparse() || fs.floppy().extra_zero_modes > 0);
  for (PathKind kind : {PathKind::pressure, PathKind::phi, PathKind::gamma}) {
    SCOPED_TRACE(static_cast<int>(kind));
    const FrozenEvaluation ed = fd.evaluate(j.packing), es = fs.evaluate(j.packing);
    const Tangent td = fd.tangent(j.packing, kind, ed), ts = fs.tangent(j.packing, kind, es);
    // Both carry round-off ~ eps cond (cond = lambda_max / lambda_min reaches 1e8 at P = 1e-7),
    // and the dense eigenvalues an absolute ~1e-15 lambda_max.
    const double lmax = largest_eigenvalue_magnitude(es.Hs), lmin = td.min_eigenvalue;
    ASSERT_GT(lmin, 0);
    const double tol = std::max(1e-8, 1e-14 * lmax / lmin);
    EXPECT_LT((ts.v - td.v).cwiseAbs().maxCoeff(), tol * td.v.cwiseAbs().maxCoeff());
    EXPECT_LT(std::abs(ts.dlnlambda - td.dlnlambda), tol * std::abs(td.dlnlambda) + 1e-300);
    const double tol_lambda = std::max(1e-8 * lmin, 1e-14 * lmax);
    EXPECT_LT(std::abs(ts.min_eigenvalue - lmin), tol_lambda);
    EXPECT_LT(std::abs(fs.stability(j.packing, kind, es) - fd.stability(j.packing, kind, ed)), tol_lambda);
    // Predict a small step along the tangent (a tenth of the overlaps) and correct back onto the
    // family. The corrector stops at residuals ~1e-13, which leave the state free by ~1e-13 / lmin.
    const double dtau = 0.1 * c.P;
    Packing pd = j.packing, ps = j.packing;
    FrozenNetwork::predict(pd, kind, td, dtau);
    FrozenNetwork::predict(ps, kind, td, dtau);  // the same predicted state for both
    const CorrectorResult rd = fd.correct(pd, kind, c.P), rs = fs.correct(ps, kind, c.P);
    ASSERT_TRUE(rd.converged);
    EXPECT_TRUE(rs.converged) << rs.residual;
    EXPECT_LT((ps.q - pd.q).cwiseAbs().maxCoeff(), std::max(1e-10, 1e-13 / lmin));
    EXPECT_LT(std::abs(ps.box.L - pd.box.L), std::max(1e-12, 1e-13 / lmin));
    EXPECT_LE(rs.iterations, rd.iterations + 1);
  }
}

TEST_P(SparseFollowCase, FollowedPressurePathEqualsDense) {
  const Case c = GetParam();
  const CompressionResult& j = test::jammed(c.N, c.R, c.P, c.seed);
  ASSERT_TRUE(j.converged) << j.message;
  EngineOptions o = test::path_options(PathKind::pressure, c.P, 0.01, {0.0025, 0.005, 0.0075}, SampleDetail::moduli);
  o.linear_algebra = LinearAlgebra::dense;
  const PathResult d = follow_path(j.packing, o);
  o.linear_algebra = LinearAlgebra::sparse;
  const PathResult s = follow_path(j.packing, o);
  ASSERT_TRUE(d.completed) << d.message;
  ASSERT_TRUE(s.completed) << s.message;
  ASSERT_EQ(s.events.size(), d.events.size());
  for (size_t k = 0; k < d.events.size(); ++k) {
    EXPECT_EQ(s.events[k].kind, d.events[k].kind);
    EXPECT_EQ(s.events[k].point, d.events[k].point);
    EXPECT_NEAR(s.events[k].gamma, d.events[k].gamma, 1e-10);
    EXPECT_NEAR(s.events[k].dG, d.events[k].dG, 1e-7 * std::abs(d.events[k].dG) + 1e-12);
  }
  ASSERT_EQ(s.families.size(), d.families.size());
  for (size_t f = 0; f < d.families.size(); ++f) {
    ASSERT_EQ(s.families[f].samples.size(), d.families[f].samples.size());
    for (size_t k = 0; k < d.families[f].samples.size(); ++k) {
      const Sample &a = d.families[f].samples[k], &b = s.families[f].samples[k];
      EXPECT_NEAR(b.phi, a.phi, 1e-12);
      EXPECT_LT(rel(b.G, a.G), 1e-8);
      EXPECT_LT(rel(b.min_eigenvalue, a.min_eigenvalue), 1e-7);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Packings, SparsePathCase,
                         ::testing::Values(Case{16, 1.5, 1e-7, 3}, Case{16, 2.0, 1e-5, 1}, Case{16, 1.5, 1e-4, 2},
                                           Case{32, 1.0, 1e-4, 2}, Case{64, 1.0, 1e-3, 1}),
                         [](const auto& info) { return test::case_label(info.param); });
// Well-conditioned paths (their jump changes included). Near-singular ones agree only to
// ~eps cond, and a jump's FIRE relaxation can amplify that (N = 32, R = 1.5, P = 1e-5, seed 1:
// phi after a jump differs by 1e-10, G by 6e-6), so they are not compared here.
INSTANTIATE_TEST_SUITE_P(Paths, SparseFollowCase,
                         ::testing::Values(Case{16, 2.0, 1e-5, 1}, Case{32, 1.0, 1e-4, 2}, Case{64, 1.0, 1e-3, 1}),
                         [](const auto& info) { return test::case_label(info.param); });

}  // namespace
}  // namespace phigamma
