// The Newton static solver against independent answers: a 1-D chain under a finite uniform
// stretch (every bond at r0 (1 + eps): the reaction is the law's own tension), a central
// finite-difference check of the bond tangent K_b = k_t n n^T + (T/r)(I - n n^T), quadratic
// Newton convergence, and the rigid-mode pins carrying no load.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "bridge/bond_tangent.hpp"
#include "bridge/lattice_material.hpp"
#include "pm/bond_forces.hpp"
#include "pm/shapes.hpp"
#include "validation/elastic_test.hpp"
#include "validation/static_equilibrium.hpp"

namespace {

constexpr double r0 = 0.002, kb = 8.660254037844386e7, rho = 2700;

pm::BuiltModel hex_model(int p, int q, pm::Vec3 hi) {
  auto m = bridge::make_hex_material(p, q, kb, r0, r0, rho);
  auto b = pm::build_model(bridge::single_phase_model_spec(m, pm::make_box(2, {0, 0, 0}, hi)));
  b.model.classes.finalize();
  return b;
}

// One row of 12 particles, x prescribed at the ends to +-L eps/2 about the centre, y held on
// every particle: the interior must space itself uniformly at r0 (1 + eps) and each end feels
// the tension T = -F(r0 (1 + eps)) of pm's law.
TEST(StaticEquilibrium, ChainUnderFiniteStretchMatchesTheLaw) {
  const int nx = 12;
  auto b = hex_model(3, 5, {(nx - 1) * r0 + 0.1 * r0, 0.1 * r0, 0});
  ASSERT_EQ(b.state.particles.size(), std::size_t(nx));
  pm::Group all{"all", {}}, ends{"ends", {0, nx - 1}};
  for (int i = 0; i < nx; ++i)
    all.particles.push_back(std::uint32_t(i));
  b.model.groups = {all, ends};
  const double c = 0.5 * (nx - 1) * r0;
  for (double eps : {1e-4, 0.05, -0.03}) {
    auto ux = [&](const pm::Vec3& X) { return pm::Vec3{eps * (X[0] - c), 0, 0}; };
    const auto s = validation::solve_static(b.model, b.state, {{"ends", 1, ux}, {"all", 2, ux}});
    ASSERT_TRUE(s.converged);
    const double T = -b.model.classes.classes[1].law.force(r0 * (1 + eps));
    for (int i = 0; i < nx; ++i)
      EXPECT_NEAR(s.u[std::size_t(2 * i)], eps * (i * r0 - c), 1e-12 * r0) << eps << " " << i;
    EXPECT_NEAR(s.reaction[2 * (nx - 1)], T, 1e-9 * std::abs(T)) << eps;
    EXPECT_NEAR(s.reaction[0], -T, 1e-9 * std::abs(T)) << eps;
    std::printf("chain eps %+.0e: T = %.6e N, Newton steps %d, |R| %.2e N\n", eps, T, s.iterations,
                s.residual);
    if (std::abs(eps) > 0.01) {
      EXPECT_GE(s.iterations, 3); // a nonlinear law needs more than the linear step
    }
  }
}

TEST(StaticEquilibrium, TangentMatchesFiniteDifferences) {
  auto b = hex_model(7, 14, {6 * r0, 5 * r0, 0});
  const std::size_t n = b.state.particles.size();
  Eigen::VectorXd x(long(2 * n)), zero = Eigen::VectorXd::Zero(long(2 * n));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-0.02 * r0, 0.02 * r0);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 2; ++c)
      x[long(2 * i) + c] = b.state.particles.x[std::size_t(c)][i] + U(rng);
  const auto sys = bridge::assemble_bond_system(b.state.slots, b.model.classes, 2, n, x, zero);
  Eigen::VectorXd du(long(2 * n));
  for (long d = 0; d < du.size(); ++d)
    du[d] = U(rng);
  const double h = 1e-4;
  const auto fp =
      bridge::assemble_bond_system(b.state.slots, b.model.classes, 2, n, x, h * du, false);
  const auto fm =
      bridge::assemble_bond_system(b.state.slots, b.model.classes, 2, n, x, -h * du, false);
  const Eigen::VectorXd fd = -(fp.force - fm.force) / (2 * h);
  const Eigen::VectorXd Kdu = sys.K * du;
  const double err = (fd - Kdu).norm() / Kdu.norm();
  std::printf("tangent vs central differences: relative error %.2e\n", err);
  EXPECT_LT(err, 1e-6);
  // Energy: f = -dU/dx, so dU along du is -f . du.
  const double dU = (fp.energy - fm.energy) / (2 * h);
  EXPECT_NEAR(dU, -sys.force.dot(du), 1e-6 * std::abs(dU));
}

// Per-bond rest-length scales s and stiffness weights w (random networks; pm/bond_slots.hpp):
// the tangent's force is pm's kernel's, F_b(r) = w s F_c(r / s), its K the derivative of that
// force and its energy the potential of it.
TEST(StaticEquilibrium, TangentWithBondScalesMatchesTheKernelAndFiniteDifferences) {
  auto b = hex_model(7, 14, {8 * r0, 7 * r0, 0});
  const std::size_t n = b.state.particles.size();
  pm::BondSlots& sl = b.state.slots;
  sl.rest_scale.assign(sl.neighbour.size(), 1.0);
  sl.stiffness_scale.assign(sl.neighbour.size(), 1.0);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> us(0.8, 1.2), uw(0.5, 2.0);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < sl.stride; ++k) {
      const std::size_t a = sl.slot(i, k);
      if (!sl.intact(a) || sl.neighbour[a] < i)
        continue;
      const std::size_t pa = sl.partner_slot(i, sl.neighbour[a]);
      sl.rest_scale[a] = sl.rest_scale[pa] = us(rng);
      sl.stiffness_scale[a] = sl.stiffness_scale[pa] = uw(rng);
    }
  Eigen::VectorXd x(long(2 * n)), zero = Eigen::VectorXd::Zero(long(2 * n));
  std::uniform_real_distribution<double> U(-0.02 * r0, 0.02 * r0);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 2; ++c) {
      x[long(2 * i) + c] = b.state.particles.x[std::size_t(c)][i] + U(rng);
      b.state.particles.x[std::size_t(c)][i] = x[long(2 * i) + c];
    }
  const auto sys = bridge::assemble_bond_system(sl, b.model.classes, 2, n, x, zero);
  std::vector<std::uint8_t> over;
  pm::compute_bond_forces(sl, b.model.classes, b.state.particles, over);
  double fmax = 0, ferr = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 2; ++c) {
      fmax = std::max(fmax, std::abs(sys.force[long(2 * i) + c]));
      ferr = std::max(
          ferr, std::abs(sys.force[long(2 * i) + c] - b.state.particles.f[std::size_t(c)][i]));
    }
  EXPECT_LT(ferr, 1e-10 * fmax);
  EXPECT_NEAR(sys.energy, pm::bond_energy(sl, b.model.classes, b.state.particles),
              1e-10 * std::abs(sys.energy));
  Eigen::VectorXd du(long(2 * n));
  for (long d = 0; d < du.size(); ++d)
    du[d] = U(rng);
  const double h = 1e-4;
  const auto fp = bridge::assemble_bond_system(sl, b.model.classes, 2, n, x, h * du, false);
  const auto fm = bridge::assemble_bond_system(sl, b.model.classes, 2, n, x, -h * du, false);
  const Eigen::VectorXd fd = -(fp.force - fm.force) / (2 * h);
  const Eigen::VectorXd Kdu = sys.K * du;
  const double err = (fd - Kdu).norm() / Kdu.norm();
  std::printf("scaled bonds: tangent vs central differences %.2e, force vs kernel %.2e\n", err,
              ferr / fmax);
  EXPECT_LT(err, 1e-6);
  const double dU = (fp.energy - fm.energy) / (2 * h);
  EXPECT_NEAR(dU, -sys.force.dot(du), 1e-6 * std::abs(dU));
}

TEST(StaticEquilibrium, NewtonConvergesQuadraticallyAndPinsCarryNoLoad) {
  validation::ElasticSpecimen sp;
  sp.material = bridge::make_hex_material(3, 5, kb, r0, r0, rho);
  sp.width_r0 = sp.height_r0 = 16;
  sp.strain = 0.01; // large enough for a visibly nonlinear response
  const auto t = validation::run_elastic_test(sp);
  const auto& h = t.solve.residual_history;
  std::printf("Newton |R|:");
  for (double r : h)
    std::printf(" %.2e", r);
  std::printf("  (|reactions| %.2e N, %d pinned)\n", t.solve.reaction_norm, t.solve.pinned);
  ASSERT_TRUE(t.solve.converged);
  EXPECT_LE(t.solve.residual, 1e-10 * t.solve.reaction_norm);
  ASSERT_GE(h.size(), 4u);
  // Quadratic: once in the basin, each residual is far below the previous one squared-ish.
  EXPECT_LT(h[2] / h[1], 0.1);
  EXPECT_LT(h[3] / h[2], h[2] / h[1]);
  EXPECT_EQ(t.solve.pinned, 1); // the lateral translation (rotation is held by the grips)
  EXPECT_LT(t.solve.pinned_reaction, 1e-8 * t.solve.reaction_norm);
  // The grips balance: equal and opposite axial reactions.
  EXPECT_NEAR(t.F_hi, t.F_lo, 1e-8 * t.F);
}

} // namespace
