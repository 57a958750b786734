// Tests of src/mechanics/modulus_report (`phigamma modulus`): P and Sigma are the state's, of every
// contact, as `phigamma eval` reports them, also where a particle counted as a rattler carries force.
#include <gtest/gtest.h>

#include <cmath>

#include "mechanics/modulus_report.hpp"
#include "model/stress.hpp"
#include "support/jammed_packings.hpp"
#include "support/stored_states.hpp"

namespace phigamma {
namespace {

TEST(ModulusReport, PressureAndShearStressAreThoseOfEveryContact) {
  for (double R : {1.0, 2.0}) {
    const CompressionResult& c = test::jammed(6, R, 1e-4, 1);
    const Packing& p = c.packing;
    const ModulusReport r = modulus_report(p);
    const std::vector<Term> terms = test::active_terms_of(p);
    EXPECT_EQ(r.P, pressure(terms, p.box)) << "R = " << R;
    EXPECT_EQ(r.Sigma, shear_stress(terms, p.box)) << "R = " << R;
    EXPECT_NEAR(r.P, c.pressure, 1e-12 * c.pressure) << "R = " << R;
    EXPECT_FALSE(r.force_on_rattlers()) << "R = " << R << ": rattler force " << r.rattler_force;
  }
}

// N = 6 disks, the state before a contact_open jump of a fixed-P path at P = 1e-6 (seed 3, gamma =
// 0.50348): two disks are held by two opposite contacts each. The count rule calls them rattlers;
// the network without them carries P = 6.06e-7 and is not force balanced.
TEST(ModulusReport, ARattlerThatCarriesForceIsFlaggedAndKeepsItsShareOfThePressure) {
  const Packing p = test::stored_packing(
      1.0, 0x1.798f5c9066afcp+1, 0x1.01c8ad351a3d1p-1,
      {0x1.3b4a46ed3eed5p+1, 0x1.20b91aacb84e2p-2, 0x1.9a9fafcab911ep+1, 0x1.e603c337b83a3p-1,
       0x1.3a2d1d102ec5p+1, 0x1.9b507b987f6bfp+0, 0x1.0caaf0fdec84ap+1, 0x1.605c4595622f9p+1,
       -0x1.aa4b6b65d43fep-1, -0x1.bbeca041051acp-1, 0x1.75501626a85adp+0, 0x1.e0212abd46ab8p-1});
  const ModulusReport r = modulus_report(p);
  EXPECT_EQ(r.count.rattlers, 2);
  EXPECT_NEAR(r.P, 1e-6, 1e-15);
  EXPECT_LT(r.max_residual, 1e-14);
  EXPECT_TRUE(r.force_on_rattlers());
  EXPECT_GT(r.rattler_force, 0.5 * r.max_contact_force);
}

}  // namespace
}  // namespace phigamma
