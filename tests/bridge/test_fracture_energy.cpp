// Fracture energy of a straight crack: bond counts and energies.
#include <gtest/gtest.h>

#include <cmath>

#include "bridge/bond_properties.hpp"
#include "bridge/fracture_energy.hpp"
#include "bridge_test_support.hpp"

namespace {

TEST(FractureEnergy, HexRowCrack) {
  const auto m = bt::hex(7, 14, pm::BreakRule::CriticalStretch, 1e-3);
  const auto b = bridge::bond_properties(bridge::resolve_shells(m)[0]);
  const auto f = bridge::fracture_energies(m);
  // Along a row: each site of the row above has two bonds down: 2 bonds per r0.
  EXPECT_NEAR(f[0].bond_density * bt::r0, 2.0, 1e-13);
  EXPECT_NEAR(f[0].energy / (2.0 / bt::r0 * b.break_energy / m.thickness), 1.0, 1e-13);
  // Across the rows (zigzag): one horizontal bond and one diagonal per row height h, and the
  // other diagonal of the next row: 4 / (sqrt(3) r0).
  EXPECT_NEAR(f[1].bond_density * bt::r0, 4.0 / std::sqrt(3.0), 1e-13);
  EXPECT_GT(f[1].energy, f[0].energy);
}

TEST(FractureEnergy, BccPlanes) {
  const auto m = bt::bcc(0.5);
  const auto sh = bridge::resolve_shells(m);
  const double dU1 = bridge::bond_properties(sh[0]).break_energy;
  const double dU2 = bridge::bond_properties(sh[1]).break_energy;
  const double a = 2 * bt::r0 / std::sqrt(3.0);
  const auto f = bridge::fracture_energies(m);
  // {100}: layers a/2 apart, a^2 per site; a cut between layers crosses the 4 nearest bonds
  // of each site above and 2 next-shell bonds (from the two layers above) per a^2. From the
  // formula: nearest (1/2) 8 (a/2) / (a^3/2) = 4 / a^2; next (1/2) 2 a / (a^3/2) = 2 / a^2.
  EXPECT_NEAR(f[0].bond_density * a * a, 6.0, 1e-12);
  EXPECT_NEAR(f[0].energy / ((4 * dU1 + 2 * dU2) / (a * a)), 1.0, 1e-12);
}

} // namespace
