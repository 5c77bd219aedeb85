// The force law against its closed forms and finite differences, for every pair the paper uses.
#include <gtest/gtest.h>

#include <cmath>

#include "pm/force_law.hpp"

namespace {

using pm::PowerLaw;

struct PQ {
  int p, q;
};
class ForceLawTest : public ::testing::TestWithParam<PQ> {};

constexpr double r0 = 0.002;
constexpr double k = 8.660254e7;

TEST_P(ForceLawTest, EquilibriumAtRestLength) {
  const auto law = PowerLaw::from_stiffness(GetParam().p, GetParam().q, k, r0);
  EXPECT_NEAR(law.force(r0), 0.0, 1e-12 * k * r0);
  EXPECT_NEAR(law.rest_length(), r0, 1e-14);
}

TEST_P(ForceLawTest, ForceIsMinusDerivativeOfPotential) {
  const auto law = PowerLaw::from_stiffness(GetParam().p, GetParam().q, k, r0);
  for (double s : {0.85, 0.95, 1.0, 1.05, 1.2, 1.5}) {
    const double r = s * r0, h = 1e-6 * r0;
    const double fd = -(law.potential(r + h) - law.potential(r - h)) / (2 * h);
    EXPECT_NEAR(law.force(r), fd, 1e-6 * std::abs(law.force(r)) + 1e-9 * k * r0) << "r/r0 = " << s;
  }
}

TEST_P(ForceLawTest, StiffnessAndPeakMatchClosedForms) {
  const auto [p, q] = GetParam();
  const auto law = PowerLaw::from_stiffness(p, q, k, r0);
  const double h = 1e-7 * r0;
  EXPECT_NEAR(-(law.force(r0 + h) - law.force(r0 - h)) / (2 * h), k, 1e-6 * k);
  const double rm = r0 * std::pow(double(q) / p, 1.0 / (q - p));
  EXPECT_NEAR(law.peak_distance(), rm, 1e-14);
  EXPECT_NEAR(law.stiffness(rm), 0.0, 1e-9 * k); // dF/dr = 0 at the peak
  EXPECT_NEAR(-law.force(rm), law.peak_force(), 1e-12 * law.peak_force());
  // Well depth U(inf) - U(r0) = -U(r0).
  EXPECT_NEAR(law.well_depth(), -law.potential(r0), 1e-12 * law.well_depth());
}

TEST_P(ForceLawTest, KernelPowersMatchStdPow) {
  const auto [p, q] = GetParam();
  const auto law = PowerLaw::from_stiffness(p, q, k, r0);
  for (double s : {0.9, 1.0, 1.1}) {
    const double r = s * r0;
    const double expect = law.force(r) / r;
    const double got = pm::RuntimeExponents::force_over_r(1.0 / r, law.G, law.H, p, q);
    EXPECT_NEAR(got, expect, 1e-12 * std::abs(law.G / std::pow(r, p + 1)));
    const double u = pm::RuntimeExponents::potential(1.0 / r, law.G, law.H, p, q);
    EXPECT_NEAR(u, law.potential(r), 1e-12 * std::abs(law.potential(r)));
  }
}

INSTANTIATE_TEST_SUITE_P(PaperPairs, ForceLawTest,
                         ::testing::Values(PQ{7, 14}, PQ{5, 10}, PQ{2, 10}, PQ{3, 5}, PQ{7, 13}));

TEST(ForceLaw, FixedExponentKernelEqualsRuntimeKernel) {
  const auto law = PowerLaw::from_stiffness(7, 14, k, r0);
  const double inv_r = 1.0 / (1.03 * r0);
  const double fixed = pm::FixedExponents<7, 14>::force_over_r(inv_r, law.G, law.H, 0, 0);
  const double runtime = pm::RuntimeExponents::force_over_r(inv_r, law.G, law.H, 7, 14);
  EXPECT_NEAR(fixed, runtime, 1e-14 * std::abs(law.G * std::pow(inv_r, 8))); // round-off only
}

TEST(ForceLaw, PaperTableOfBondProperties) {
  // physics.md section 1: r_m/r0 and F_max/(k r0).
  struct Row {
    int p, q;
    double rm, fmax;
  };
  for (const Row& row : {Row{7, 14, 1.104, 0.0357}, Row{5, 10, 1.149, 0.0500},
                         Row{2, 10, 1.223, 0.0669}, Row{3, 5, 1.291, 0.0930}}) {
    const auto law = PowerLaw::from_stiffness(row.p, row.q, k, r0);
    EXPECT_NEAR(law.peak_distance() / r0, row.rm, 6e-4);
    EXPECT_NEAR(law.peak_force() / (k * r0), row.fmax, 6e-5);
  }
}

TEST(ForceLaw, RejectsBadExponents) {
  EXPECT_THROW(PowerLaw::from_stiffness(7, 7, k, r0), std::invalid_argument);
  EXPECT_THROW(PowerLaw::from_stiffness(1, 5, k, r0), std::invalid_argument);
}

} // namespace
