// Multi-phase: constants per bond type and Voigt / Reuss bounds.
#include <gtest/gtest.h>

#include <cmath>

#include "bridge/cauchy_born.hpp"
#include "bridge/elastic_constants.hpp"
#include "bridge/mixture.hpp"
#include "bridge_test_support.hpp"

namespace {

// The paper's composite: matrix (7,14), phase I (3,5), phase II (5,10), mixed pairs (2,10).
bridge::MultiPhaseMaterial composite() {
  bridge::MultiPhaseMaterial mp;
  mp.lattice = pm::LatticeKind::Hex2D;
  mp.r0 = bt::r0;
  mp.thickness = bt::r0;
  mp.phases = {{"matrix", 2700}, {"I", 2700}, {"II", 3300}};
  auto bt_ = [](const char* n, const char* a, const char* b, int p, int q, double k) {
    return bridge::make_bond_type(n, a, b, p, q, k, pm::BreakRule::PeakForce);
  };
  mp.bond_types = {bt_("m-m", "matrix", "matrix", 7, 14, bt::k),
                   bt_("I-I", "I", "I", 3, 5, 0.5 * bt::k),
                   bt_("II-II", "II", "II", 5, 10, 0.8 * bt::k),
                   bt_("m-I", "matrix", "I", 2, 10, 0.3 * bt::k),
                   bt_("m-II", "matrix", "II", 2, 10, 0.3 * bt::k),
                   bt_("I-II", "I", "II", 2, 10, 0.3 * bt::k)};
  return mp;
}

TEST(Mixture, BondTypeConstants) {
  const auto mp = composite();
  const auto c = bridge::bond_type_constants(mp);
  ASSERT_EQ(c.size(), 6u);
  EXPECT_FALSE(c[0].interface);
  EXPECT_TRUE(c[3].interface);
  // Each type's E from its own k: E = 2 k / (sqrt(3) t).
  EXPECT_NEAR(c[1].report.plate->E / (2 * 0.5 * bt::k / (std::sqrt(3.0) * bt::r0)), 1.0, 1e-14);
  EXPECT_NEAR(c[3].report.plate->E / (2 * 0.3 * bt::k / (std::sqrt(3.0) * bt::r0)), 1.0, 1e-14);
  // Interface density: mean of the two phases.
  EXPECT_DOUBLE_EQ(c[4].report.material.density, 3000);
  EXPECT_EQ(c[3].report.shells[0].p, 2);
  EXPECT_EQ(c[3].report.shells[0].q, 10);
}

TEST(Mixture, VoigtReussOfIsotropicPhases) {
  const auto mp = composite();
  const std::vector<double> f{0.6, 0.3, 0.1};
  const auto b = bridge::phase_mixture_bounds(mp, f);
  // Hex phases: mu_a = sqrt(3) k_a / (4 t), K_a = 2 mu_a (in-plane); Voigt K, mu are the means,
  // Reuss the harmonic means; E = 4 K mu / (K + mu).
  const double ks[] = {1.0, 0.5, 0.8};
  double mu_v = 0, mu_r = 0;
  for (int a = 0; a < 3; ++a) {
    const double mu = std::sqrt(3.0) * ks[a] * bt::k / (4 * bt::r0);
    mu_v += f[a] * mu;
    mu_r += f[a] / mu;
  }
  mu_r = 1 / mu_r;
  auto E = [](double mu) { return 4 * (2 * mu) * mu / (3 * mu); };
  EXPECT_NEAR(b.E_voigt / E(mu_v), 1.0, 1e-12);
  EXPECT_NEAR(b.E_reuss / E(mu_r), 1.0, 1e-12);
  EXPECT_NEAR(b.nu_voigt, 1.0 / 3.0, 1e-12);
  EXPECT_LT(b.E_reuss, b.E_voigt);
  EXPECT_NEAR(b.density, 0.6 * 2700 + 0.3 * 2700 + 0.1 * 3300, 1e-9);
}

TEST(Mixture, SinglePhaseBoundsCoincide) {
  const Eigen::MatrixXd C = bridge::elastic_stiffness(bt::bcc(0.3));
  const auto b = bridge::voigt_reuss({C, C}, {0.4, 0.6}, {1000, 1000});
  EXPECT_LT((b.voigt - C).norm(), 1e-12 * C.norm());
  EXPECT_LT((b.reuss - C).norm(), 1e-9 * C.norm());
  EXPECT_NEAR(b.E_voigt / bridge::cubic_constants(C).E100, 1.0, 1e-12);
}

TEST(Mixture, RejectsBadFractions) {
  const auto mp = composite();
  EXPECT_THROW(bridge::phase_mixture_bounds(mp, {0.5, 0.2, 0.2}), std::invalid_argument);
  EXPECT_THROW(bridge::phase_mixture_bounds(mp, {1.2, -0.2, 0.0}), std::invalid_argument);
  EXPECT_THROW(bridge::phase_mixture_bounds(mp, {1.0}), std::invalid_argument);
}

} // namespace
