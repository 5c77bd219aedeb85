// Finite hex specimens: effective modulus from pm-built models against Cauchy-Born.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "bridge/finite_specimen.hpp"
#include "bridge_test_support.hpp"

namespace {

int square_rows(int nx) {
  return int(std::lround(nx / (std::sqrt(3.0) / 2)));
}

TEST(FiniteSpecimen, AlongRowsIsExactForAnySize) {
  // Uniaxial stress along x leaves the diagonals unloaded: the affine state is an exact
  // equilibrium of the strip, surface rows included.
  for (int n : {4, 16, 40}) {
    const auto f = bridge::finite_specimen_modulus(bt::hex(7, 14), n, square_rows(n), 0);
    EXPECT_NEAR(f.E_eff / f.E_cauchy_born, 1.0, 1e-9) << n;
  }
}

TEST(FiniteSpecimen, AcrossRowsApproachesCauchyBornFromBelow) {
  const auto m = bt::hex(7, 14);
  std::vector<double> inv, ratio;
  double prev = 0;
  for (int n : {8, 16, 32, 64}) {
    const auto f = bridge::finite_specimen_modulus(m, n, square_rows(n), 1);
    const double r = f.E_eff / f.E_cauchy_born;
    std::printf("nx %3d ny %3d particles %6zu  E_eff/E = %.6f  E_energy/E_eff = %.6f\n", n, f.ny,
                f.particles, r, f.E_energy / f.E_eff);
    EXPECT_LT(r, 1.0);
    EXPECT_GT(r, prev); // monotone in size
    prev = r;
    // pm's own energy of the deformed specimen agrees with the linear model to O(eps (p+q)).
    EXPECT_NEAR(f.U_pm / f.U_linear, 1.0, 1e-3);
    inv.push_back(1.0 / n);
    ratio.push_back(r);
  }
  // Linear extrapolation in 1/nx from the two largest specimens: the intercept is 1.
  const double slope = (ratio[3] - ratio[2]) / (inv[3] - inv[2]);
  const double intercept = ratio[3] - slope * inv[3];
  std::printf("1/nx extrapolation: E_inf/E_CB = %.5f (slope %.3f)\n", intercept, slope);
  EXPECT_NEAR(intercept, 1.0, 5e-3);
}

TEST(FiniteSpecimen, RejectsBcc) {
  EXPECT_THROW(bridge::finite_specimen_modulus(bt::bcc(), 8, 8), std::invalid_argument);
}

} // namespace
