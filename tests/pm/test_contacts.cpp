// Anti-interpenetration contacts: two blocks head-on, paper mode vs nearest-neighbour only.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "pm/errors.hpp"
#include "test_support.hpp"

namespace {

using namespace pmtest;

// Two 12 x 10 r0 blocks 3 r0 apart (a void strip cuts the bonds), moving at each other.
pm::ModelSpec two_blocks(pm::ContactMode mode, double speed) {
  pm::ModelSpec s = hex_spec(27 * r0, 10 * r0);
  s.specimen.voids = {pm::make_box(2, {12.2 * r0, -r0, 0}, {14.8 * r0, 11 * r0, 0})};
  s.groups = {{"left", pm::make_box(2, {-r0, -r0, 0}, {12.2 * r0, 11 * r0, 0})},
              {"right", pm::make_box(2, {14.8 * r0, -r0, 0}, {28 * r0, 11 * r0, 0})}};
  s.initial_velocities = {{"left", 1, {speed, 0, 0}}, {"right", 1, {-speed, 0, 0}}};
  s.contacts.mode = mode;
  s.contacts.law.activation = 0.5 * r0;
  s.contacts.law.stiffness = k;
  s.contacts.candidate_radius = 10 * r0;
  s.contacts.skin = 0.3 * r0;
  return s;
}

struct Outcome {
  double min_gap; // smallest x(right) - x(left) over rows, relative to r0, at the end
  double vx_left; // mean x velocity of the left block at the end [m/s]
  double e_rel;   // |E_end - E_0| / E_0
  std::size_t rebuilds;
};

Outcome collide(pm::ContactMode mode) {
  const double speed = 100.0;
  pm::Simulation sim = make_sim(two_blocks(mode, speed), 0.2);
  const auto& g = sim.model().groups;
  const double e0 = sim.energy().kinetic;
  // Long enough for the blocks to pass through each other completely if nothing stops them.
  const double t_end = 30 * r0 / speed;
  while (sim.state().time < t_end)
    sim.step();
  const auto& p = sim.state().particles;
  double max_left = -1e9, min_right = 1e9, vx = 0;
  for (auto i : g[0].particles) {
    max_left = std::max(max_left, p.x[0][i]);
    vx += p.v[0][i];
  }
  for (auto i : g[1].particles)
    min_right = std::min(min_right, p.x[0][i]);
  const pm::EnergyLedger e = sim.energy();
  return {(min_right - max_left) / r0, vx / double(g[0].particles.size()),
          std::abs(e.kinetic + e.bond + e.contact - e0) / e0, sim.contacts().rebuilds()};
}

TEST(Contacts, WithoutContactsBlocksPassThroughEachOther) {
  const Outcome o = collide(pm::ContactMode::Off);
  EXPECT_LT(o.min_gap, -10.0); // the left block's front is far beyond the right block's back
  EXPECT_NEAR(o.vx_left, 100.0, 1e-9);
}

TEST(Contacts, DynamicModeStopsThemHeadOnAndConservesEnergy) {
  const Outcome o = collide(pm::ContactMode::Dynamic);
  EXPECT_GT(o.min_gap, 0.0);
  EXPECT_LT(o.vx_left, 0.0); // bounced back
  EXPECT_LT(o.e_rel, 1e-3);
  EXPECT_GT(o.rebuilds, 1u);
}

TEST(Contacts, PaperModeStopsThemHeadOn) {
  const Outcome o = collide(pm::ContactMode::Paper);
  EXPECT_GT(o.min_gap, 0.0);
  EXPECT_LT(o.vx_left, 0.0);
  EXPECT_LT(o.e_rel, 1e-3);
}

// Smallest distance between two particles that are not bonded (brute force, small systems).
double min_nonbonded_distance(const pm::Simulation& sim) {
  const auto& p = sim.state().particles;
  const auto& sl = sim.state().slots;
  double best = 1e9;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double d = pm::norm(p.position(i) - p.position(j));
      if (d >= best)
        continue;
      bool bonded = false;
      for (int kk = 0; kk < sl.stride; ++kk)
        bonded = bonded || (sl.neighbour[sl.slot(i, kk)] == j && sl.intact(sl.slot(i, kk)));
      if (!bonded)
        best = d;
    }
  return best;
}

// A ductile (3,5) block crushed against a fixed base by a rigid punch at 200 m/s: with
// nearest neighbours only, particles that were not neighbours come within 1/400 r0 of each
// other (lattice interpenetration); with the paper's second neighbours (R = 10 r0,
// r1 = 0.1 r0) they stay more than 1/100 r0 apart. The punch is a prescribed motion, i.e. an
// unlimited force, so a finite contact stiffness (here 20 k) bounds, but cannot forbid,
// close approach; measured: 0.00025 r0 without and 0.0196 r0 with contacts.
double crushed_min_distance(pm::ContactMode mode) {
  pm::ModelSpec s = hex_spec(20 * r0, 14 * r0, 3, 5, pm::BreakRule::PeakForce);
  s.groups = {{"base", pm::make_box(2, {-r0, -r0, 0}, {21 * r0, 0.5 * r0, 0})},
              {"punch", pm::make_box(2, {-r0, 12.5 * r0, 0}, {21 * r0, 15 * r0, 0})}};
  pm::ConstraintSpec base, punch;
  base.name = base.group = "base";
  base.mask = 3;
  punch.name = punch.group = "punch";
  punch.mask = 3;
  punch.velocity[1] = pm::TimeFunction::constant(-200.0);
  s.constraints = {base, punch};
  s.contacts.mode = mode;
  s.contacts.law.activation = 0.1 * r0; // the paper's r1
  s.contacts.law.stiffness = 20 * k;
  s.contacts.candidate_radius = 10 * r0;
  s.contacts.skin = 0.3 * r0;
  pm::Simulation sim = make_sim(s, 0.3, 0.5);
  double best = 1e9;
  while (sim.state().time < 3 * r0 / 200.0) { // the punch travels 3 r0
    for (int n = 0; n < 20; ++n)
      sim.step();
    best = std::min(best, min_nonbonded_distance(sim));
  }
  return best / r0;
}

TEST(Contacts, PaperModePreventsLatticeInterpenetrationThatNearestOnlyAllows) {
  const double nn_only = crushed_min_distance(pm::ContactMode::Off);
  const double paper = crushed_min_distance(pm::ContactMode::Paper);
  std::printf("min non-bonded distance / r0: nearest-only %.4f, paper mode %.4f\n", nn_only, paper);
  EXPECT_LT(nn_only, 0.002);
  EXPECT_GT(paper, 0.01);
}

// A platen (phase "steel") dropped on a specimen ("rock") standing on a rigid base, in one
// lattice, the two phases declared a contact-only pair: no bond joins them, so the platen is
// stopped and thrown back by the contact law alone, and the energy is conserved.
pm::ModelSpec platen_on_rock(pm::ContactMode mode) {
  pm::ModelSpec s = platen_on_base(20 * r0, 12 * r0, 8.5 * r0);
  s.initial_velocities = {{"platen", 2, {0, -50.0, 0}}};
  s.contacts.mode = mode;
  s.contacts.law.activation = 0.5 * r0;
  s.contacts.law.stiffness = k;
  s.contacts.candidate_radius = 10 * r0;
  s.contacts.skin = 0.3 * r0;
  return s;
}

TEST(Contacts, ContactOnlyPairRepelsAndNeverBonds) {
  pm::Simulation sim = make_sim(platen_on_rock(pm::ContactMode::Dynamic), 0.2);
  const auto& p0 = sim.state().particles;
  const auto& slots = sim.state().slots;
  // No bond between the phases.
  for (std::size_t i = 0; i < p0.size(); ++i)
    for (int kk = 0; kk < slots.stride; ++kk) {
      const std::size_t sl = slots.slot(i, kk);
      if (slots.intact(sl))
        ASSERT_EQ(p0.phase[i], p0.phase[slots.neighbour[sl]]) << "bond across phases at " << i;
    }
  const auto& platen = sim.model().groups[0].particles;
  const double e0 = sim.energy().kinetic;
  const double t_end = 12 * r0 / 50.0;
  double min_distance = 1e9; // between a platen and a rock particle, every 50 steps
  while (sim.state().time < t_end) {
    sim.step();
    if (sim.state().step % 50)
      continue;
    const auto& p = sim.state().particles;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = 0; j < p.size(); ++j)
        if (p.phase[i] == 1 && p.phase[j] == 0)
          min_distance =
              std::min(min_distance, std::hypot(p.x[0][i] - p.x[0][j], p.x[1][i] - p.x[1][j]));
  }
  double vy = 0;
  for (auto i : platen)
    vy += sim.state().particles.v[1][i];
  vy /= double(platen.size());
  EXPECT_GT(vy, 0.0) << "the platen bounces back off the rock";
  // Activation 0.5 r0: a platen particle is pushed back before it comes much closer.
  EXPECT_GT(min_distance, 0.3 * r0) << "the platen never sinks into the rock";
  std::printf("contact-only platen: closest approach %.3f r0, rebound vy %.2f m/s\n",
              min_distance / r0, vy);
  const pm::EnergyLedger e = sim.energy();
  EXPECT_LT(std::abs(e.kinetic + e.bond + e.contact - e0) / e0, 5e-3);
  EXPECT_EQ(sim.state().broken_bonds, 0u);
}

TEST(Contacts, ContactOnlyPairsNeedContactsOn) {
  EXPECT_THROW(pm::build_model(platen_on_rock(pm::ContactMode::Off)), pm::ModelError);
}

} // namespace
