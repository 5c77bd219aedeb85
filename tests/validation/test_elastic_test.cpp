// The virtual elastic test: E_eff of hex2d specimens against the Cauchy-Born (bridge) value
// (exact along the rows, approaching from below across them as the free zig-zag edges matter
// less), BCC boxes, and the PM-FEM displacement comparison.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "bridge/lattice_material.hpp"
#include "validation/dynamic_check.hpp"
#include "validation/elastic_test.hpp"
#include "validation/fem_comparison.hpp"

namespace {

constexpr double r0 = 0.002, kb = 8.660254037844386e7, rho = 2700;

validation::ElasticSpecimen hex(double size, int axis, double strain = 1e-5) {
  validation::ElasticSpecimen s;
  s.material = bridge::make_hex_material(3, 5, kb, r0, r0, rho);
  s.width_r0 = s.height_r0 = size;
  s.axis = axis;
  s.strain = strain;
  return s;
}

TEST(ElasticTest, AlongRowsIsTheCauchyBornModulus) {
  for (double size : {8.0, 24.0}) {
    const auto t = validation::run_elastic_test(hex(size, 0));
    std::printf("hex x %3.0f r0: E_eff/E_CB = %.6f nu = %.5f (%d Newton)\n", size,
                t.E_eff / t.E_bridge, t.nu_eff, t.solve.iterations);
    EXPECT_NEAR(t.E_eff / t.E_bridge, 1.0, 1e-4);
    EXPECT_NEAR(t.nu_eff, 1.0 / 3.0, 1e-4);
    EXPECT_NEAR(t.E_energy / t.E_eff, 1.0, 1e-3);
  }
}

TEST(ElasticTest, AcrossRowsConvergesToTheBridgeFromBelow) {
  double prev = 0;
  for (double size : {20.0, 40.0, 80.0, 128.0}) {
    const auto t = validation::run_elastic_test(hex(size, 1));
    const double r = t.E_eff / t.E_bridge;
    std::printf("hex y %3.0f r0 (%zu particles): E_eff/E_CB = %.6f nu = %.5f, %d Newton, %.2f s\n",
                size, t.particles, r, t.nu_eff, t.solve.iterations, t.solve.wall_s);
    EXPECT_LT(r, 1.0);
    EXPECT_GT(r, prev);
    prev = r;
  }
  EXPECT_NEAR(prev, 1.0, 0.005); // the largest specimen (128 r0) within 0.5 %
}

TEST(ElasticTest, BccBoxApproachesTheBridge) {
  double prev_err = 1e9;
  for (double size : {4.0, 8.0, 12.0}) {
    validation::ElasticSpecimen s;
    s.material = bridge::make_bcc_material(7, 14, kb, 7, 14, 0.5 * kb, r0, rho);
    s.width_r0 = s.height_r0 = s.depth_r0 = size;
    s.axis = 2;
    s.strain = 1e-5;
    const auto t = validation::run_elastic_test(s);
    const double err = std::abs(t.E_eff / t.E_bridge - 1);
    std::printf("bcc z %3.0f r0 (%zu particles): E_eff/E_CB = %.6f nu = %.5f (CB %.5f), %d "
                "Newton, %s, %.2f s\n",
                size, t.particles, t.E_eff / t.E_bridge, t.nu_eff, t.nu_bridge, t.solve.iterations,
                t.solve.solver.c_str(), t.solve.wall_s);
    EXPECT_LT(err, prev_err);
    prev_err = err;
  }
}

TEST(ElasticTest, PmMatchesFemDisplacements) {
  const auto t = validation::run_elastic_test(hex(40, 1, 1e-4));
  const auto c = validation::compare_with_fem(t, 3 * r0);
  std::printf("hex y 40 r0: F_pm %.5e N, F_fem %.5e N, E_fit/E_in %.6f; L2 %.3e (interior "
              "%.3e), max %.3e (interior %.3e), %zu interior points, %s %.2f s\n",
              t.F, c.F_fem, c.E_fit / c.E_in, c.all.l2, c.interior.l2, c.all.max, c.interior.max,
              c.interior.points, c.solver.c_str(), c.wall_s);
  EXPECT_NEAR(c.E_fit, t.E_eff, 1e-3 * t.E_eff); // the FEM box is the nominal specimen
  EXPECT_LT(c.all.l2, 0.02);
  EXPECT_LT(c.interior.l2, c.all.l2);
}

// The slow dynamic run (pm::make_run_plan, Simulation::step) averages to the static modulus.
TEST(ElasticTest, SlowDynamicRunAveragesToTheStaticModulus) {
  const auto d = validation::dynamic_elastic_check(hex(16, 1, 1e-4).material, 16, 1e-4);
  std::printf("dynamic 16 r0: %zu particles, %llu steps (dt %.3e s, T1 %.3e s), <F> = %.5e N "
              "(std %.2e), E_dyn/E_static = %.5f, E_static/E_CB = %.5f, %.2f s\n",
              d.particles, (unsigned long long)d.steps, d.dt, d.period, d.F_mean, d.F_std,
              d.E_dyn / d.E_static, d.E_static / d.E_bridge, d.wall_s);
  EXPECT_NEAR(d.E_dyn / d.E_static, 1.0, 0.003);
  EXPECT_LT(d.F_std, 0.02 * d.F_mean); // the slow ramp leaves little ringing
}

} // namespace
