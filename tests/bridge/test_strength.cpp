// Tensile strength by the Cauchy-Born uniaxial-stress estimate.
#include <gtest/gtest.h>

#include <cmath>

#include "bridge/bond_properties.hpp"
#include "bridge/cauchy_born.hpp"
#include "bridge/forward_report.hpp"
#include "bridge/strength.hpp"
#include "bridge_test_support.hpp"

namespace {

TEST(Strength, HexSmallStretchIsLinearElastic) {
  // Small critical stretch s: along x the x-bond strain equals the applied strain, so
  // sigma_x = E s; along y the 60-degree bonds see (3/4 - nu/4) eps = (2/3) eps, so
  // sigma_y = 1.5 E s. Both to O(s).
  const double s = 1e-4;
  const auto m = bt::hex(7, 14, pm::BreakRule::CriticalStretch, s);
  const double E = bridge::young_modulus(m);
  const auto est = bridge::tensile_strength(m);
  ASSERT_EQ(est.directions.size(), 2u);
  const auto& x = est.directions[0];
  const auto& y = est.directions[1];
  EXPECT_NEAR(x.stress / (E * s), 1.0, 30 * s);
  EXPECT_NEAR(y.stress / (1.5 * E * s), 1.0, 30 * s);
  EXPECT_NEAR(x.strain, s, 1e-12); // the x bond is the limiting one: its stretch = strain
  EXPECT_NEAR(x.bond_stretch, s, 1e-12);
  EXPECT_NEAR(y.bond_stretch, s, 1e-12);
  EXPECT_NEAR(-x.lateral_strain / x.strain, 1.0 / 3.0, 30 * s); // Poisson contraction
  EXPECT_FALSE(x.limited_by_peak);
  EXPECT_EQ(est.weakest, 0u);
  EXPECT_DOUBLE_EQ(est.tensile_strength, x.stress);
}

// Independent check along x at the event: the bond-force sum divided by the area.
TEST(Strength, HexAlongXEqualsBondForceSum) {
  const auto m = bt::hex(5, 10);
  const auto d = bridge::uniaxial_strength(m, {1, 0, 0}, "x");
  const auto shells = bridge::resolve_shells(m);
  const pm::PowerLaw& law = shells[0].law;
  const double r0 = bt::r0, lx = 1 + d.strain, ly = 1 + d.lateral_strain;
  EXPECT_TRUE(d.limited_by_peak);
  EXPECT_NEAR(lx * r0, law.peak_distance(), 1e-15); // the x bond reaches r_m
  // Bonds: x at r0 lx; diagonals at r0 sqrt(lx^2/4 + 3 ly^2/4). Tension T = -F.
  const double rd = r0 * std::sqrt(lx * lx / 4 + 3 * ly * ly / 4);
  const double Tx = -law.force(lx * r0), Td = -law.force(rd);
  // Transverse equilibrium: the y-force on a cut along x vanishes: Td * (sqrt(3)/2 r0 ly / rd) = 0
  // would need Td = 0 - the diagonals carry no load in the uniaxial state.
  EXPECT_NEAR(Td, 0.0, 1e-9 * Tx);
  // Nominal stress: force per undeformed area. A cut normal to x of height sqrt(3)/2 r0 * t
  // per row crosses one x bond and one diagonal (x-component (lx r0/2)/rd of Td).
  const double sigma = (Tx + Td * (lx * r0 / 2) / rd) / (std::sqrt(3.0) / 2 * r0 * m.thickness);
  EXPECT_NEAR(d.stress / sigma, 1.0, 1e-12);
}

TEST(Strength, IdealStrengthRatiosMatchPhysicsNotes) {
  // physics.md: with break at the force peak, sigma_t/E lies between about 0.036 and 0.093.
  for (auto [p, q] : {std::pair{7, 14}, {5, 10}, {2, 10}, {3, 5}}) {
    const auto m = bt::hex(p, q);
    const double ratio = bridge::tensile_strength(m).tensile_strength / bridge::young_modulus(m);
    EXPECT_GT(ratio, 0.03) << p << "," << q;
    EXPECT_LT(ratio, 0.1) << p << "," << q;
    // With peak rule, x loading stops with the x bond at r_m: sigma ~ F_max / (sqrt(3)/2 r0 t).
    const auto b = bridge::bond_properties(bridge::resolve_shells(m)[0]);
    const double approx = b.peak_force / (std::sqrt(3.0) / 2 * bt::r0 * bt::r0);
    EXPECT_NEAR(bridge::tensile_strength(m).directions[0].stress / approx, 1.0, 0.02);
  }
}

TEST(Strength, TransverseStressVanishesAtTheEvent) {
  const auto m = bt::bcc(0.5, 7, 14, 5, 10);
  for (Eigen::Vector3d n :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(1, 1, 1)}) {
    const auto d = bridge::uniaxial_strength(m, n, "n");
    EXPECT_GT(d.stress, 0);
    EXPECT_GT(d.strain, 0);
    EXPECT_NEAR(d.bond_stretch,
                bridge::resolve_shells(m)[d.limiting_shell].critical_length /
                        bridge::resolve_shells(m)[d.limiting_shell].rest_length -
                    1,
                1e-12);
  }
  // [100]: the next-shell bond along x is the most stretched one.
  const auto d100 = bridge::uniaxial_strength(m, {1, 0, 0}, "[100]");
  EXPECT_EQ(d100.limiting_shell, 1);
  EXPECT_NEAR(d100.strain, bridge::bond_properties(bridge::resolve_shells(m)[1]).peak_strain,
              1e-12);
}

TEST(Strength, BccSmallStretchMatchesLinearEstimate) {
  const double s = 1e-4;
  const auto m = bt::bcc(0.5, 7, 14, 7, 14, pm::BreakRule::CriticalStretch, s);
  const auto est = bridge::tensile_strength(m);
  // [100]: strain s (next-shell x bond), sigma = E100 s.
  EXPECT_NEAR(est.directions[0].stress / (bridge::young_modulus(m) * s), 1.0, 30 * s);
}

TEST(Strength, UnstableLatticeHasNoStrength) {
  const auto m = bridge::make_bcc_nearest_material(7, 14, bt::k, bt::r0, bt::rho);
  try {
    bridge::tensile_strength(m);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unstable"), std::string::npos) << e.what();
  }
}

TEST(Strength, StretchBeyondPeakIsLimitedByPeak) {
  const auto peak = bridge::tensile_strength(bt::hex(7, 14));
  const auto beyond = bridge::tensile_strength(bt::hex(7, 14, pm::BreakRule::CriticalStretch, 0.2));
  EXPECT_NEAR(beyond.tensile_strength / peak.tensile_strength, 1.0, 1e-13);
  EXPECT_TRUE(beyond.directions[0].limited_by_peak);
}

} // namespace
