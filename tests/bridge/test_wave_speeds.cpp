// Christoffel wave speeds against the closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "bridge/cauchy_born.hpp"
#include "bridge/elastic_constants.hpp"
#include "bridge/wave_speeds.hpp"
#include "bridge_test_support.hpp"

namespace {

TEST(WaveSpeeds, HexClosedForms) {
  const auto m = bt::hex();
  const Eigen::MatrixXd C = bridge::elastic_stiffness(m);
  const auto c = bridge::plate_constants(C);
  // 2-D reading: lambda_2D = mu_2D = sqrt(3) k / 4, rho_2D = m / A.
  const double mass = bridge::particle_mass(m);
  const double rho2 = mass / pm::site_measure(pm::LatticeKind::Hex2D, bt::r0);
  const double mu2 = std::sqrt(3.0) * bt::k / 4;
  for (double th : {0.0, 0.3, M_PI / 6, M_PI / 2}) {
    const auto w = bridge::wave_speeds(C, m.density, {std::cos(th), std::sin(th), 0});
    EXPECT_NEAR(w.longitudinal / std::sqrt(3 * mu2 / rho2), 1.0, 1e-13);
    EXPECT_NEAR(w.transverse_fast / std::sqrt(mu2 / rho2), 1.0, 1e-13);
    EXPECT_NEAR(w.longitudinal / std::sqrt((c.lambda + 2 * c.mu) / m.density), 1.0, 1e-13);
    EXPECT_NEAR(w.longitudinal / w.transverse_fast, std::sqrt(3.0), 1e-13);
  }
  // c_L^2 = (9/8) k r0^2 / m.
  const auto w = bridge::wave_speeds(C, m.density, {1, 0, 0});
  EXPECT_NEAR(w.longitudinal / std::sqrt(9.0 / 8.0 * bt::k * bt::r0 * bt::r0 / mass), 1.0, 1e-13);
}

TEST(WaveSpeeds, BccClosedForms) {
  const auto m = bt::bcc(0.35);
  const Eigen::MatrixXd C = bridge::elastic_stiffness(m);
  const auto c = bridge::cubic_constants(C);
  const double r = m.density;
  auto check = [&](Eigen::Vector3d n, double L, double T1, double T2) {
    const auto w = bridge::wave_speeds(C, r, n);
    EXPECT_NEAR(w.longitudinal / std::sqrt(L / r), 1.0, 1e-12) << n.transpose();
    EXPECT_NEAR(w.transverse_fast / std::sqrt(std::max(T1, T2) / r), 1.0, 1e-12) << n.transpose();
    EXPECT_NEAR(w.transverse_slow / std::sqrt(std::min(T1, T2) / r), 1.0, 1e-12) << n.transpose();
  };
  check({1, 0, 0}, c.C11, c.C44, c.C44);
  check({1, 1, 0}, (c.C11 + c.C12 + 2 * c.C44) / 2, c.C44, (c.C11 - c.C12) / 2);
  check({1, 1, 1}, (c.C11 + 2 * c.C12 + 4 * c.C44) / 3, (c.C11 - c.C12 + c.C44) / 3,
        (c.C11 - c.C12 + c.C44) / 3);
}

TEST(WaveSpeeds, NearestOnlyBccHasAZeroShearSpeed) {
  const auto m = bridge::make_bcc_nearest_material(7, 14, bt::k, bt::r0, bt::rho);
  const auto w = bridge::wave_speeds(bridge::elastic_stiffness(m), m.density, {1, 1, 0});
  EXPECT_LT(w.transverse_slow, 1e-6 * w.longitudinal); // (C11 - C12)/2 = 0
}

} // namespace
