// Bond properties against the closed forms and the table of physics.md section 1.
#include <gtest/gtest.h>

#include <cmath>

#include "bridge/bond_properties.hpp"
#include "bridge_test_support.hpp"

namespace {

struct Row {
  int p, q;
  double rm, peak_strain, fmax, stiffening;
};

TEST(BondProperties, PaperPairsMatchTable) {
  // physics.md, section 1 (3-4 significant digits).
  const Row rows[] = {{7, 14, 1.104, 0.104, 0.0357, 7.4},
                      {5, 10, 1.149, 0.149, 0.0500, 4.5},
                      {2, 10, 1.223, 0.223, 0.0669, 3.6},
                      {3, 5, 1.291, 0.291, 0.0930, 2.4}};
  for (const Row& r : rows) {
    const auto shells = bridge::resolve_shells(bt::hex(r.p, r.q));
    const bridge::BondProperties b = bridge::bond_properties(shells[0]);
    EXPECT_NEAR(b.peak_distance / bt::r0, r.rm, 1e-3) << r.p << "," << r.q;
    EXPECT_NEAR(b.peak_strain, r.peak_strain, 1e-3);
    EXPECT_NEAR(b.peak_force / (b.k * bt::r0), r.fmax, 1e-4);
    EXPECT_NEAR(b.compression_stiffening, r.stiffening, 0.06);
  }
}

TEST(BondProperties, ClosedForms) {
  const int p = 7, q = 14;
  const auto shells = bridge::resolve_shells(bt::hex(p, q));
  const bridge::BondProperties b = bridge::bond_properties(shells[0]);
  EXPECT_NEAR(b.k / bt::k, 1.0, 1e-14);
  EXPECT_NEAR(b.H / (b.G * std::pow(bt::r0, q - p)), 1.0, 1e-14);
  EXPECT_NEAR(b.peak_distance / (bt::r0 * std::pow(double(q) / p, 1.0 / (q - p))), 1.0, 1e-14);
  EXPECT_NEAR(b.peak_force / (b.G / std::pow(b.peak_distance, p) * (q - p) / q), 1.0, 1e-14);
  EXPECT_NEAR(b.well_depth / (b.G * (q - p) / ((p - 1.0) * (q - 1.0) * std::pow(bt::r0, p - 1))),
              1.0, 1e-13);
  // Well depth = k r0^2 / ((p-1)(q-1)).
  EXPECT_NEAR(b.well_depth / (bt::k * bt::r0 * bt::r0 / 78.0), 1.0, 1e-13);
  // Peak rule: break at r_m, energy U(r_m) - U(r0).
  EXPECT_DOUBLE_EQ(b.break_length, b.peak_distance);
  EXPECT_NEAR(b.break_energy,
              shells[0].law.potential(b.peak_distance) - shells[0].law.potential(bt::r0), 1e-20);
}

TEST(BondProperties, CriticalStretchBreakEnergyIsHarmonicForSmallStretch) {
  const double s = 1e-4;
  const auto shells = bridge::resolve_shells(bt::hex(7, 14, pm::BreakRule::CriticalStretch, s));
  const bridge::BondProperties b = bridge::bond_properties(shells[0]);
  EXPECT_NEAR(b.break_length, bt::r0 * (1 + s), 1e-18);
  EXPECT_NEAR(b.break_stretch, s, 1e-12);
  // U(r0(1+s)) - U(r0) = k (s r0)^2 / 2 (1 + O(s)).
  EXPECT_NEAR(b.break_energy / (0.5 * bt::k * s * s * bt::r0 * bt::r0), 1.0, 30 * s);
  // Critical length is the break length, shorter than r_m.
  EXPECT_DOUBLE_EQ(shells[0].critical_length, b.break_length);
}

} // namespace
