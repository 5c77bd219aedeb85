// The inverse bridge: round trips, targets that cannot be met, and the MD mapping.
#include <gtest/gtest.h>

#include <cmath>

#include "bridge/bond_properties.hpp"
#include "bridge/calibration.hpp"
#include "bridge/cauchy_born.hpp"
#include "bridge/forward_report.hpp"
#include "bridge/md_mapping.hpp"
#include "bridge/strength.hpp"
#include "bridge/wave_speeds.hpp"
#include "bridge_test_support.hpp"

namespace {

void expect_throws_with(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "expected an error mentioning '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Calibration, HexRoundTrip) {
  for (auto [p, q] : {std::pair{7, 14}, {5, 10}, {2, 10}, {3, 5}, {7, 13}})
    for (double ratio : {1e-4, 1e-3, 0.02}) {
      bridge::CalibrationTarget t;
      t.lattice = pm::LatticeKind::Hex2D;
      t.E = 30e9;
      t.sigma_t = ratio * t.E;
      t.density = 2650;
      t.r0 = 0.002;
      t.p = p;
      t.q = q;
      const bridge::Calibration c = bridge::calibrate(t);
      const auto& m = c.material;
      EXPECT_EQ(m.bond.rule, pm::BreakRule::CriticalStretch);
      EXPECT_NEAR(bridge::young_modulus(m) / t.E, 1.0, 1e-14);
      EXPECT_NEAR(bridge::poisson_ratio(m), 1.0 / 3.0, 1e-14);
      EXPECT_NEAR(bridge::tensile_strength(m).tensile_strength / t.sigma_t, 1.0, 5e-12)
          << p << "," << q << " ratio " << ratio;
      EXPECT_DOUBLE_EQ(m.density, t.density);
      EXPECT_DOUBLE_EQ(m.thickness, t.r0);
      // Condition (1): H = G r0^(q-p).
      const auto law = bridge::resolve_shells(m)[0].law;
      EXPECT_NEAR(law.rest_length() / t.r0, 1.0, 1e-14);
      // Small strengths: s ~ sigma_t / E (x bond limits).
      if (ratio <= 1e-3) {
        EXPECT_NEAR(m.bond.critical_stretch / ratio, 1.0, 40 * ratio);
      }
    }
}

TEST(Calibration, BccRoundTrip) {
  for (double nu : {0.1, 0.25, 0.4})
    for (auto [p, q] : {std::pair{7, 14}, {3, 5}}) {
      bridge::CalibrationTarget t;
      t.lattice = pm::LatticeKind::Bcc3D;
      t.E = 60e9;
      t.sigma_t = 5e-4 * t.E;
      t.density = 3000;
      t.r0 = 0.002;
      t.p = p;
      t.q = q;
      t.nu = nu;
      const auto c = bridge::calibrate(t);
      EXPECT_NEAR(bridge::young_modulus(c.material) / t.E, 1.0, 1e-13);
      EXPECT_NEAR(bridge::poisson_ratio(c.material) / nu, 1.0, 1e-13);
      // Nested root finds on strains ~1e-4 with an absolute round-off floor ~1e-16.
      EXPECT_NEAR(bridge::tensile_strength(c.material).tensile_strength / t.sigma_t, 1.0, 5e-12);
      EXPECT_NEAR(c.k_next / c.k, (1 / nu - 2) / 3, 1e-14);
    }
  // Next-shell ratio as the second elastic constant.
  bridge::CalibrationTarget t;
  t.lattice = pm::LatticeKind::Bcc3D;
  t.E = 60e9;
  t.sigma_t = 1e8;
  t.density = 3000;
  t.r0 = 0.002;
  t.next_ratio = 0.3;
  const auto c = bridge::calibrate(t);
  EXPECT_NEAR(c.k_next / c.k, 0.3, 1e-14);
  EXPECT_NEAR(bridge::young_modulus(c.material) / t.E, 1.0, 1e-13);
}

TEST(Calibration, IdealStrengthGivesPeakRule) {
  const auto m = bt::hex(7, 14);
  bridge::CalibrationTarget t;
  t.E = bridge::young_modulus(m);
  t.sigma_t = bridge::tensile_strength(m).tensile_strength;
  t.density = bt::rho;
  t.r0 = bt::r0;
  const auto c = bridge::calibrate(t);
  EXPECT_EQ(c.material.bond.rule, pm::BreakRule::PeakForce);
  EXPECT_NEAR(c.k / bt::k, 1.0, 1e-14);
}

TEST(Calibration, ClosureQEquals2P) {
  bridge::CalibrationTarget t;
  t.E = 40e9;
  t.sigma_t = 4e7;
  t.density = 2700;
  t.r0 = 0.002;
  t.p = 6;
  t.q = 12;
  const auto c = bridge::calibrate(t);
  EXPECT_EQ(c.material.bond.nearest.q, 12);
  EXPECT_NEAR(bridge::tensile_strength(c.material).tensile_strength / t.sigma_t, 1.0, 1e-12);
}

TEST(Calibration, TargetsThatCannotBeMet) {
  bridge::CalibrationTarget t;
  t.E = 50e9;
  t.sigma_t = 1e7;
  t.density = 2700;
  t.r0 = 0.002;
  t.nu = 0.25;
  expect_throws_with([&] { bridge::calibrate(t); }, "nu = 1/3");
  t.nu.reset();
  t.sigma_t = 0.2 * t.E;
  expect_throws_with([&] { bridge::calibrate(t); }, "exceeds the ideal strength");
  t.sigma_t = 1e7;
  t.lattice = pm::LatticeKind::Bcc3D;
  t.nu = 0.5;
  expect_throws_with([&] { bridge::calibrate(t); }, "(0, 1/2)");
  t.nu = -0.1;
  expect_throws_with([&] { bridge::calibrate(t); }, "(0, 1/2)");
  t.nu.reset();
  t.lattice = pm::LatticeKind::Bcc3DNearest;
  expect_throws_with([&] { bridge::calibrate(t); }, "unstable");
  t.lattice = pm::LatticeKind::Hex2D;
  t.E = -1;
  expect_throws_with([&] { bridge::calibrate(t); }, "must be positive");
}

TEST(Calibration, NoteExplainsStretchBelowPeak) {
  bridge::CalibrationTarget t;
  t.E = 50e9;
  t.sigma_t = 1e7; // sigma_t / E = 2e-4
  t.density = 2700;
  t.r0 = 0.002;
  const auto c = bridge::calibrate(t);
  bool found = false;
  for (const auto& n : c.notes)
    found = found || n.find("well below the peak") != std::string::npos;
  EXPECT_TRUE(found);
}

TEST(MdMapping, LennardJonesLawAndScaling) {
  // Argon-like LJ: eps = 1.65e-21 J, sigma = 3.4e-10 m, m = 6.63e-26 kg.
  const bridge::LjModel md{1.65e-21, 3.4e-10, 6.63e-26};
  for (auto lattice : {pm::LatticeKind::Hex2D, pm::LatticeKind::Bcc3D}) {
    const auto map = bridge::map_lj_to_pm(md, lattice, 0.002);
    EXPECT_EQ(map.md_law.p, 7);
    EXPECT_EQ(map.md_law.q, 13);
    EXPECT_NEAR(map.md_spacing / (std::pow(2.0, 1.0 / 6) * md.sigma), 1.0, 1e-14);
    // U at r_eq is -eps (U(inf) = 0).
    EXPECT_NEAR(map.md_law.potential(map.md_spacing) / -md.epsilon, 1.0, 1e-13);
    EXPECT_NEAR(map.md_law.stiffness(map.md_spacing) /
                    (72 * md.epsilon / (std::pow(2.0, 1.0 / 3) * md.sigma * md.sigma)),
                1.0, 1e-13);
    // The MD lattice's nearest law is the LJ law itself.
    const auto md_law = bridge::resolve_shells(map.md)[0].law;
    EXPECT_NEAR(md_law.G / map.md_law.G, 1.0, 1e-14);
    EXPECT_NEAR(md_law.H / map.md_law.H, 1.0, 1e-13);
    // Invariants: E, nu, density, wave speed, sigma_t / E.
    EXPECT_NEAR(bridge::young_modulus(map.pm) / bridge::young_modulus(map.md), 1.0, 1e-12);
    EXPECT_NEAR(bridge::poisson_ratio(map.pm) / bridge::poisson_ratio(map.md), 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(map.pm.density, map.md.density);
    EXPECT_NEAR(bridge::tensile_strength(map.pm).tensile_strength /
                    bridge::tensile_strength(map.md).tensile_strength,
                1.0, 1e-10);
    const auto c_md =
        bridge::wave_speeds(bridge::elastic_stiffness(map.md), map.md.density, {1, 0, 0});
    const auto c_pm =
        bridge::wave_speeds(bridge::elastic_stiffness(map.pm), map.pm.density, {1, 0, 0});
    EXPECT_NEAR(c_pm.longitudinal / c_md.longitudinal, 1.0, 1e-12);
    // Mass x s^3, well depth x s^3.
    EXPECT_NEAR(bridge::particle_mass(map.pm) / (md.mass * std::pow(map.scale, 3)), 1.0, 1e-12);
    EXPECT_NEAR(bridge::resolve_shells(map.pm)[0].law.well_depth() /
                    (md.epsilon * map.energy_scale),
                1.0, 1e-12);
  }
}

} // namespace
