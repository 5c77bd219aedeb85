// Bond breaking at its threshold, and each boundary condition doing what it says.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace {

using namespace pmtest;

// Two particles of row 0; particle 1 is pulled along +x at v, particle 0 held fixed.
pm::ModelSpec pulled_pair(double v, pm::BreakRule rule, double stretch = 0) {
  pm::ModelSpec s = hex_spec(r0, 0.1 * r0, 7, 14, rule);
  s.bond_types[0].critical_stretch = stretch;
  s.groups = {{"left", pm::make_box(2, {-0.1 * r0, -r0, 0}, {0.1 * r0, r0, 0})},
              {"right", pm::make_box(2, {0.9 * r0, -r0, 0}, {1.1 * r0, r0, 0})}};
  pm::ConstraintSpec fix;
  fix.name = fix.group = "left";
  fix.mask = 3;
  pm::ConstraintSpec pull;
  pull.name = pull.group = "right";
  pull.mask = 3;
  pull.velocity[0] = pm::TimeFunction::constant(v);
  s.constraints = {fix, pull};
  return s;
}

TEST(Fracture, BondBreaksAtTheFirstStepBeyondItsThresholdAndIsRecorded) {
  for (auto [rule, stretch] : {std::pair{pm::BreakRule::PeakForce, 0.0},
                               std::pair{pm::BreakRule::CriticalStretch, 0.013}}) {
    const double v = 3.0; // [m/s]
    pm::Simulation sim = make_sim(pulled_pair(v, rule, stretch), 0.3);
    const pm::BondClass& bc = sim.model().classes.classes[1];
    const double rb =
        rule == pm::BreakRule::PeakForce ? bc.law.peak_distance() : r0 * (1 + stretch);
    EXPECT_NEAR(bc.break_length, rb, 1e-15);
    std::uint64_t expected_step = 0;
    std::vector<pm::BreakEvent> events;
    while (events.empty() && sim.state().step < 2000000) {
      sim.step();
      const auto& p = sim.state().particles;
      const double r = std::hypot(p.x[0][1] - p.x[0][0], p.x[1][1] - p.x[1][0]);
      if (expected_step == 0 && r > rb)
        expected_step = sim.state().step;
      events = sim.take_break_events();
      if (events.empty()) {
        ASSERT_LE(r, rb) << "bond still intact beyond its break length";
      }
    }
    ASSERT_EQ(events.size(), 1u);
    const pm::BreakEvent& e = events[0];
    EXPECT_EQ(e.step, expected_step);
    EXPECT_EQ(e.i, 0u);
    EXPECT_EQ(e.j, 1u);
    EXPECT_GT(e.stretch * r0, rb);
    EXPECT_LT(e.stretch * r0 - rb, v * sim.model().dt * 1.000001); // within one step of travel
    EXPECT_NEAR(e.energy, bc.law.potential(e.stretch * r0) - bc.law.potential(r0),
                1e-12 * std::abs(e.energy));
    EXPECT_NEAR(e.midpoint[0], 0.5 * e.stretch * r0, 1e-12);
    EXPECT_EQ(sim.state().broken_bonds, 1u);
    EXPECT_EQ(sim.state().slots.intact_count(0), 0);
    EXPECT_EQ(sim.state().slots.intact_count(1), 0);
    EXPECT_DOUBLE_EQ(sim.state().slots.damage(0), 1.0);
    EXPECT_DOUBLE_EQ(sim.state().broken_energy, e.energy);
    // After breaking no force acts between the two.
    sim.step();
    EXPECT_EQ(sim.state().particles.f[0][1], 0.0);
  }
}

TEST(Boundary, FixedGroupStaysAndPrescribedVelocityIsFollowed) {
  pm::Simulation sim = make_sim(pulled_pair(2.0, pm::BreakRule::Never), 0.3);
  const auto x0 = sim.state().particles.position(0);
  const auto x1 = sim.state().particles.position(1);
  for (int s = 0; s < 1000; ++s)
    sim.step();
  const auto& p = sim.state().particles;
  EXPECT_EQ(p.position(0), x0);
  EXPECT_NEAR(p.x[0][1] - x1[0], 2.0 * sim.state().time, 1e-12 * r0);
  EXPECT_EQ(p.x[1][1], x1[1]);
  // The fixed particle feels the bond: the support reaction is non-zero and opposite.
  EXPECT_GT(p.f[0][0], 0.0);
  EXPECT_NEAR(p.f[0][0], -p.f[0][1], 1e-9 * std::abs(p.f[0][0]));
}

TEST(Boundary, VelocityTableAndAccelerationHistoryIntegrateExactly) {
  pm::ModelSpec s = hex_spec(20 * r0, 10 * r0);
  s.groups = {{"left", pm::make_box(2, {-0.1 * r0, -r0, 0}, {0.6 * r0, 11 * r0, 0})},
              {"right", pm::make_box(2, {19.4 * r0, -r0, 0}, {20.1 * r0, 11 * r0, 0})}};
  pm::ConstraintSpec table;
  table.name = table.group = "left";
  table.mask = 1; // x only; y free
  table.velocity[0] = pm::TimeFunction::table({0.0, 1e-5, 2e-5}, {0.0, -4.0, -4.0});
  pm::ConstraintSpec acc;
  acc.name = acc.group = "right";
  acc.mask = 1;
  acc.velocity[0] =
      pm::TimeFunction::integral_of(pm::TimeFunction::constant(1e5), 0.0); // a = 1e5 m/s^2
  s.constraints = {table, acc};
  pm::Simulation sim = make_sim(s, 0.3);
  const auto& p = sim.state().particles;
  const std::uint32_t l = sim.model().groups[0].particles[0];
  const std::uint32_t r = sim.model().groups[1].particles[0];
  const double xl0 = p.x[0][l], xr0 = p.x[0][r];
  while (sim.state().time < 2e-5)
    sim.step();
  const double t = sim.state().time;
  // Exact integral of the table: ramp to -4 m/s over 1e-5 s, then constant.
  const double ul = -0.5 * 4.0 * 1e-5 - 4.0 * (t - 1e-5);
  // Midpoint velocities integrate t^2/2 exactly for constant acceleration.
  const double ur = 0.5 * 1e5 * t * t;
  EXPECT_NEAR(p.x[0][l] - xl0, ul, 1e-3 * std::abs(ul));
  EXPECT_NEAR(p.x[0][r] - xr0, ur, 1e-6 * ur);
  EXPECT_NE(p.v[1][l], 0.0); // the free component moved (Poisson contraction)
}

TEST(Boundary, InitialVelocityOfAGroupAndMomentumThereafter) {
  pm::ModelSpec s = hex_spec(20 * r0, 10 * r0);
  s.groups = {{"top", pm::make_box(2, {-r0, 7.9 * r0, 0}, {21 * r0, 11 * r0, 0})}};
  s.initial_velocities = {{"top", 2, {0, -20.0, 0}}};
  pm::Simulation sim = make_sim(s, 0.3);
  const auto& p = sim.state().particles;
  const double m = sim.model().motion[0].mass;
  auto py = [&]() {
    double sum = 0;
    for (double v : p.v[1])
      sum += m * v;
    return sum;
  };
  const double p0 = py();
  EXPECT_NEAR(p0, -20.0 * m * double(sim.model().groups[0].particles.size()), 1e-12 * std::abs(p0));
  for (int k = 0; k < 3000; ++k)
    sim.step();
  EXPECT_NEAR(py(), p0, 1e-9 * std::abs(p0)); // traction-free elsewhere: momentum conserved
}

TEST(Energy, LedgerBalancesUnderPrescribedPullingWithFracture) {
  pm::ModelSpec s = hex_spec(30 * r0, 12 * r0, 7, 14, pm::BreakRule::PeakForce);
  s.groups = {{"left", pm::make_box(2, {-r0, -r0, 0}, {0.6 * r0, 13 * r0, 0})},
              {"right", pm::make_box(2, {29.4 * r0, -r0, 0}, {31 * r0, 13 * r0, 0})}};
  pm::ConstraintSpec fix;
  fix.name = fix.group = "left";
  fix.mask = 3;
  pm::ConstraintSpec pull;
  pull.name = pull.group = "right";
  pull.mask = 1;
  pull.velocity[0] = pm::TimeFunction::table({0, 2e-5}, {0, 50.0});
  s.constraints = {fix, pull};
  pm::Simulation sim = make_sim(s, 0.2);
  double max_rel = 0, max_work = 0;
  while (sim.state().time < 2e-4) {
    for (int k = 0; k < 200; ++k)
      sim.step();
    const pm::EnergyLedger e = sim.energy();
    max_work = std::max(max_work, std::abs(e.work));
    max_rel = std::max(max_rel, std::abs(e.residual()) / std::max(std::abs(e.work), 1e-30));
  }
  EXPECT_GT(sim.state().broken_bonds, 0u) << "the pull should fracture the strip";
  EXPECT_GT(max_work, 0.0);
  std::printf("max |residual| / work = %.3e, broken bonds %llu\n", max_rel,
              (unsigned long long)sim.state().broken_bonds);
  EXPECT_LT(max_rel, 2e-2);
}

} // namespace
