// Strength disorder: reproducible from its seed, with the stated distribution, the class's
// break length its weakest bond's, and every bond breaking at its own length.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace {

using namespace pmtest;

pm::ModelSpec disordered(std::uint64_t seed, pm::StrengthDisorder::Kind kind) {
  pm::ModelSpec s = hex_spec(60 * r0, 40 * r0, 7, 14, pm::BreakRule::PeakForce);
  s.strength_disorder.kind = kind;
  s.strength_disorder.seed = seed;
  s.strength_disorder.weibull_modulus = 6;
  s.strength_disorder.normal_spread = 0.1;
  return s;
}

// The factors xi = eps_bond / eps_class of every bond (i < j).
std::vector<double> factors(const pm::BuiltModel& b, double eps_class) {
  std::vector<double> xi;
  const auto& s = b.state.slots;
  const double rest = b.model.classes.classes[1].rest_length;
  for (std::size_t i = 0; i < b.state.particles.size(); ++i)
    for (int k = 0; k < s.stride; ++k) {
      const std::size_t sl = s.slot(i, k);
      if (s.bond_class[sl] && s.neighbour[sl] > i)
        xi.push_back((std::sqrt(s.break2[sl]) / rest - 1.0) / eps_class);
    }
  return xi;
}

TEST(Heterogeneity, WeibullFactorsAreSeededWithMeanOneAndTheStatedSpread) {
  const auto kind = pm::StrengthDisorder::Kind::Weibull;
  const pm::BuiltModel plain =
      pm::build_model(hex_spec(60 * r0, 40 * r0, 7, 14, pm::BreakRule::PeakForce));
  const double eps =
      plain.model.classes.classes[1].break_length / plain.model.classes.classes[1].rest_length - 1;
  const pm::BuiltModel a = pm::build_model(disordered(7, kind));
  const pm::BuiltModel b = pm::build_model(disordered(7, kind));
  const pm::BuiltModel c = pm::build_model(disordered(8, kind));
  EXPECT_EQ(a.state.slots.break2, b.state.slots.break2) << "same seed, same bonds";
  EXPECT_NE(a.state.slots.break2, c.state.slots.break2);
  const std::vector<double> xi = factors(a, eps);
  ASSERT_GT(xi.size(), 5000u);
  double mean = 0, var = 0, lo = 1e9;
  for (double x : xi) {
    mean += x;
    lo = std::min(lo, x);
  }
  mean /= double(xi.size());
  for (double x : xi)
    var += (x - mean) * (x - mean);
  const double cv = std::sqrt(var / double(xi.size() - 1)) / mean;
  // Weibull, modulus 6, mean 1: CV = sqrt(Gamma(1 + 2/m) / Gamma(1 + 1/m)^2 - 1) = 0.1880.
  const double m = 6,
               cv_exact =
                   std::sqrt(std::tgamma(1 + 2 / m) / std::pow(std::tgamma(1 + 1 / m), 2) - 1);
  EXPECT_NEAR(mean, 1.0, 4 * cv_exact / std::sqrt(double(xi.size())));
  EXPECT_NEAR(cv, cv_exact, 0.05 * cv_exact);
  // The class breaks at its weakest bond's length (the kernel's pre-filter).
  const auto& cls = a.model.classes.classes[1];
  EXPECT_NEAR(cls.break_length / cls.rest_length - 1, lo * eps, 1e-12);
  // Both slots of a bond hold the same length.
  const auto& s = a.state.slots;
  for (std::size_t i = 0; i < a.state.particles.size(); ++i)
    for (int k = 0; k < s.stride; ++k) {
      const std::size_t sl = s.slot(i, k);
      if (s.bond_class[sl])
        ASSERT_EQ(s.break2[sl], s.break2[s.partner_slot(i, s.neighbour[sl])]);
    }
}

TEST(Heterogeneity, NormalFactorsHaveTheStatedSpread) {
  const pm::BuiltModel plain =
      pm::build_model(hex_spec(60 * r0, 40 * r0, 7, 14, pm::BreakRule::PeakForce));
  const double eps =
      plain.model.classes.classes[1].break_length / plain.model.classes.classes[1].rest_length - 1;
  const std::vector<double> xi =
      factors(pm::build_model(disordered(3, pm::StrengthDisorder::Kind::Normal)), eps);
  double mean = 0, var = 0;
  for (double x : xi)
    mean += x;
  mean /= double(xi.size());
  for (double x : xi)
    var += (x - mean) * (x - mean);
  EXPECT_NEAR(mean, 1.0, 4 * 0.1 / std::sqrt(double(xi.size())));
  EXPECT_NEAR(std::sqrt(var / double(xi.size() - 1)), 0.1, 0.005);
}

TEST(Heterogeneity, EveryBondBreaksAtItsOwnLength) {
  // A strip pulled slowly apart: each break event's length lies between the bond's own
  // break length and that plus one step's stretch increment.
  pm::ModelSpec s = disordered(11, pm::StrengthDisorder::Kind::Weibull);
  s.bond_types[0].rule = pm::BreakRule::CriticalStretch; // 1 %: reached at 4e-4 s
  s.bond_types[0].critical_stretch = 0.01;
  s.specimen.shape = pm::make_box(2, {0, 0, 0}, {30 * r0, 8 * r0, 0});
  s.groups = {{"left", pm::make_box(2, {-r0, -r0, 0}, {0.6 * r0, 9 * r0, 0})},
              {"right", pm::make_box(2, {29.4 * r0, -r0, 0}, {31 * r0, 9 * r0, 0})}};
  pm::ConstraintSpec l, rgt;
  l.name = l.group = "left";
  l.mask = 1;
  l.velocity[0] = pm::TimeFunction::constant(-2.0);
  rgt.name = rgt.group = "right";
  rgt.mask = 1;
  rgt.velocity[0] = pm::TimeFunction::constant(2.0);
  s.constraints = {l, rgt};
  pm::Simulation sim = make_sim(s, 0.3);
  const double dt = sim.model().dt;
  std::size_t checked = 0;
  while (sim.state().time < 4e-4 && checked < 50) {
    sim.step();
    const auto& slots = sim.state().slots;
    for (const pm::BreakEvent& e : sim.take_break_events()) {
      const double own = std::sqrt(slots.break2[slots.slot(e.i, int(e.slot))]);
      const double r = e.stretch * sim.model().classes.classes[e.bond_class].rest_length;
      ASSERT_GT(r, own) << "bond " << e.i << "-" << e.j << " broke before its own length";
      // In one step a bond lengthens by at most 2 * (max speed) * dt; far below 1e-3 r0 here.
      ASSERT_LT(r - own, 1e-3 * r0) << "bond " << e.i << "-" << e.j << " broke late";
      ++checked;
    }
  }
  EXPECT_GT(checked, 10u) << "the strip should break (dt " << dt << ")";
}

} // namespace
