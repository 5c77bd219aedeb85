// validate isotropy's measurement (validation/network_isotropy.hpp): on the regular hex
// lattice the window's C is the Cauchy-Born C (isotropic, nu = 1/3, E = 2 k / (sqrt(3) t));
// on a random network E is isotropic within 2 % over seeds, below the affine estimate (an
// upper bound), with the bulk modulus at its affine value (the Voronoi rule's patch test)
// so that only the shear relaxes.
#include <gtest/gtest.h>

#include <cmath>

#include "bridge/cauchy_born.hpp"
#include "pm/shapes.hpp"
#include "validation/network_isotropy.hpp"

namespace {

constexpr double r0 = 0.002, k = 1e8, rho = 2650;

pm::ModelSpec material(pm::LatticeKind kind, std::uint64_t seed) {
  pm::ModelSpec s;
  s.specimen.lattice = kind;
  s.specimen.r0 = r0;
  s.specimen.thickness = pm::lattice_dim(kind) == 2 ? r0 : 0.0;
  s.specimen.shape = pm::make_box(pm::lattice_dim(kind), {0, 0, 0}, {1, 1, 1}); // replaced
  s.specimen.base_phase = "rock";
  s.specimen.network.seed = seed;
  s.phases = {{"rock", rho}};
  pm::BondTypeSpec b;
  b.name = "rock";
  b.phase_a = b.phase_b = "rock";
  b.nearest.k = k;
  b.rule = pm::BreakRule::Never;
  s.bond_types = {b};
  return s;
}

TEST(NetworkIsotropy, HexLatticeGivesTheCauchyBornConstants) {
  validation::IsotropySpecimen spec;
  spec.spec = material(pm::LatticeKind::Hex2D, 0);
  const validation::IsotropyResult r = validation::measure_isotropy(spec);
  const double E_cb = 2 * k / (std::sqrt(3.0) * r0);
  EXPECT_NEAR(r.E_mean / E_cb, 1.0, 2e-3);
  EXPECT_LT(r.E_spread, 2e-3);
  EXPECT_NEAR(r.nu, 1.0 / 3.0, 2e-3);
  EXPECT_NEAR(r.E_mean / r.affine.E_mean, 1.0, 2e-3) << "a lattice relaxes affinely";
}

TEST(NetworkIsotropy, RandomNetworkIsIsotropicAndBelowItsAffineBound) {
  validation::IsotropySpecimen spec;
  std::vector<double> mean(6, 0.0);
  const int seeds = 4;
  for (int s = 0; s < seeds; ++s) {
    spec.spec = material(pm::LatticeKind::Random2D, 20 + s);
    const validation::IsotropyResult r = validation::measure_isotropy(spec);
    ASSERT_EQ(r.E.size(), 6u);
    for (int d = 0; d < 6; ++d)
      mean[d] += r.E[d] / seeds;
    EXPECT_LT(r.E_mean, 0.95 * r.affine.E_mean) << "non-affine relaxation lowers E";
    EXPECT_GT(r.E_mean, 0.6 * r.affine.E_mean);
    // Bulk modulus K_2D = (C11 + C12) / 2 (in-plane, 3-D reading): at its affine value.
    const double K = 0.5 * (0.5 * (r.C(0, 0) + r.C(1, 1)) + r.C(0, 1));
    const double K_aff = 0.5 * (0.5 * (r.affine.C(0, 0) + r.affine.C(1, 1)) + r.affine.C(0, 1));
    EXPECT_NEAR(K / K_aff, 1.0, 0.03) << "dilation is an exact equilibrium (patch test)";
    EXPECT_GT(r.nu, 1.0 / 3.0) << "only the shear relaxes, so nu rises above the affine 1/3";
  }
  double avg = 0, spread = 0;
  for (double e : mean)
    avg += e / 6;
  for (double e : mean)
    spread = std::max(spread, std::abs(e - avg) / avg);
  EXPECT_LT(spread, 0.02) << "seed-averaged E over six directions";
}

} // namespace
