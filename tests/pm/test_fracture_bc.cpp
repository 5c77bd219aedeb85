// Bond breaking at its threshold and on a scrambled lattice, and each boundary condition doing
// what it says.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "pm/bond_forces.hpp"
#include "pm/fracture.hpp"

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

namespace {

// Every intact bond longer than its break length, from i's side (i < j), in (i, slot) order:
// the set and order break_overstretched_bonds must produce, by a plain scan of the slots.
std::vector<std::pair<std::uint32_t, std::uint32_t>>
reference_breaks(const pm::BondSlots& slots, const pm::BondClassTable& t, const pm::Particles& p) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < slots.stride; ++k) {
      const std::size_t s = slots.slot(i, k);
      const int c = slots.bond_class[s];
      const std::uint32_t j = slots.neighbour[s];
      if (c == 0 || j < i)
        continue;
      double r2 = 0;
      for (int d = 0; d < p.dim; ++d)
        r2 += (p.x[d][i] - p.x[d][j]) * (p.x[d][i] - p.x[d][j]);
      if (r2 > (slots.break2.empty() ? t.break2[c] : slots.break2[s]))
        out.emplace_back(std::uint32_t(i), std::uint32_t(k));
    }
  return out;
}

} // namespace

TEST(Fracture, EveryOverstretchedBondOfAScrambledLatticeBreaksOnceInParticleSlotOrder) {
  // A hex and a BCC lattice with some bonds already broken, sites scrambled by up to 4 % of
  // r0 (so about a third of the bonds are beyond a 1 % critical stretch), with and without
  // per-bond break lengths (Weibull disorder): the breaks are exactly the plain scan's, in its
  // order; each bond's both slots are cleared; nothing within its length is touched.
  for (int lattice = 0; lattice < 2; ++lattice)
    for (bool disorder : {false, true}) {
      pm::ModelSpec spec = lattice == 0 ? hex_spec(40 * r0, 30 * r0) : bcc_spec(9 * r0);
      spec.bond_types[0].rule = pm::BreakRule::CriticalStretch;
      spec.bond_types[0].critical_stretch = 0.01;
      if (disorder) {
        spec.strength_disorder.kind = pm::StrengthDisorder::Kind::Weibull;
        spec.strength_disorder.weibull_modulus = 3;
        spec.strength_disorder.seed = 7;
      }
      pm::Simulation sim = make_sim(spec);
      pm::State& s = sim.mutable_state();
      const pm::BondClassTable& t = sim.model().classes;
      ASSERT_EQ(!s.slots.break2.empty(), disorder);
      std::mt19937_64 rng(11);
      std::uniform_real_distribution<double> u(-0.04 * r0, 0.04 * r0);
      for (int d = 0; d < s.particles.dim; ++d)
        for (double& x : s.particles.x[d])
          x += u(rng);
      for (std::size_t i = 0; i < s.particles.size(); i += 5) // some bonds broken already
        for (int k = 0; k < s.slots.stride; k += 2)
          if (s.slots.bond_class[s.slots.slot(i, k)] != 0) {
            const std::uint32_t j = s.slots.neighbour[s.slots.slot(i, k)];
            const std::size_t ps = s.slots.partner_slot(i, j); // j's slot of the bond
            s.slots.bond_class[s.slots.slot(i, k)] = 0;
            s.slots.bond_class[ps] = 0;
          }
      const auto expected = reference_breaks(s.slots, t, s.particles);
      ASSERT_GT(expected.size(), 100u);
      const int intact_before = [&] {
        int n = 0;
        for (std::uint8_t c : s.slots.bond_class)
          n += c != 0;
        return n;
      }();
      std::vector<std::uint8_t> all_blocks((s.particles.size() + pm::kBlock - 1) / pm::kBlock, 1);
      std::vector<pm::BreakEvent> events;
      pm::break_overstretched_bonds(s.slots, t, s.particles, all_blocks, 0.0, 1, events);
      ASSERT_EQ(events.size(), expected.size());
      for (std::size_t e = 0; e < events.size(); ++e) {
        EXPECT_EQ(events[e].i, expected[e].first);
        EXPECT_EQ(events[e].slot, expected[e].second);
        EXPECT_EQ(s.slots.bond_class[s.slots.slot(events[e].i, int(events[e].slot))], 0);
        EXPECT_EQ(s.slots.partner_slot(events[e].i, events[e].j), std::size_t(-1))
            << "the partner's slot still holds the bond";
      }
      int intact_after = 0;
      for (std::uint8_t c : s.slots.bond_class)
        intact_after += c != 0;
      EXPECT_EQ(intact_before - intact_after, 2 * int(events.size()));
      EXPECT_TRUE(reference_breaks(s.slots, t, s.particles).empty());
    }
}
