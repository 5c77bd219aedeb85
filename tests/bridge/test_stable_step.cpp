// The stable time step: identical to pm::stable_time_step, and the exact lattice maximum.
#include <gtest/gtest.h>

#include <cmath>

#include "bridge/stable_step.hpp"
#include "bridge_test_support.hpp"
#include "pm/shapes.hpp"
#include "pm/stable_time_step.hpp"

namespace {

double pm_bound(const bridge::LatticeMaterial& m, double compression) {
  const int dim = pm::lattice_dim(m.lattice);
  const double L = 6 * bt::r0;
  pm::BuiltModel b = pm::build_model(
      bridge::single_phase_model_spec(m, pm::make_box(dim, {0, 0, 0}, {L, L, dim == 3 ? L : 0.0})));
  return pm::stable_time_step(b.state.slots, b.model.classes, b.state.particles, b.model.motion,
                              b.model.mass_scale, compression, 0.0)
      .bound;
}

TEST(StableStep, MatchesPm) {
  for (const auto& m : {bt::hex(7, 14), bt::hex(3, 5), bt::bcc(0.5, 7, 14, 5, 10)})
    for (double c : {0.0, 0.1}) {
      const auto s = bridge::stable_step(m, c, 0.5);
      EXPECT_NEAR(s.bound / pm_bound(m, c), 1.0, 1e-13) << pm::to_string(m.lattice) << " c " << c;
      EXPECT_NEAR(s.dt, 0.5 * s.bound, 1e-20);
    }
}

TEST(StableStep, HexExactMaximumIsSixKOverM) {
  const auto m = bt::hex();
  const auto s = bridge::stable_step(m, 0.0, 1.0);
  const double mass = bridge::particle_mass(m);
  EXPECT_NEAR(s.omega_exact * s.omega_exact / (6 * bt::k / mass), 1.0, 1e-12);
  EXPECT_NEAR(s.omega_gershgorin * s.omega_gershgorin / (12 * bt::k / mass), 1.0, 1e-12);
  EXPECT_NEAR(s.exact_bound / s.bound, std::sqrt(2.0), 1e-12);
}

TEST(StableStep, BccExactMaximumAtZoneBoundary) {
  // The maximum is at N = (pi / a)(1,1,0), polarised along [110]: the four nearest bonds with
  // q.R = +-pi give 2 k1 (4/3) 2 = 16 k1 / 3, the x and y next-shell bonds (q.R = pi) 4 k2:
  // omega^2 = (16 k1 / 3 + 4 k2) / m (at H = (2 pi / a)(1,0,0) the next shell drops out).
  for (double ratio : {0.1, 0.5}) {
    const auto m = bt::bcc(ratio);
    const auto s = bridge::stable_step(m, 0.0, 1.0);
    const double mass = bridge::particle_mass(m);
    EXPECT_NEAR(s.omega_exact * s.omega_exact / ((16.0 / 3 + 4 * ratio) * bt::k / mass), 1.0,
                1e-12);
    EXPECT_LE(s.omega_exact, s.omega_gershgorin);
  }
  const auto m = bt::bcc(0.1);
  const auto s = bridge::stable_step(m, 0.0, 1.0);
  EXPECT_LE(s.omega_exact, s.omega_gershgorin);
}

TEST(StableStep, CompressionShortensTheStep) {
  const auto m = bt::hex(7, 14);
  EXPECT_LT(bridge::stable_step(m, 0.1, 1.0).bound, bridge::stable_step(m, 0.0, 1.0).bound / 2.5);
}

} // namespace
