// The force boundary condition: a total force F(t) spread over a group. Newton's second law
// for the whole free specimen (internal forces cancel), and the energy ledger closes with the
// work of the load booked.
#include <gtest/gtest.h>

#include <cmath>

#include "pm/errors.hpp"
#include "test_support.hpp"

namespace {

using namespace pmtest;

pm::ModelSpec pulled_bar(double force) {
  pm::ModelSpec s = hex_spec(40 * r0, 6 * r0);
  s.groups = {{"end", pm::make_box(2, {39.4 * r0, -r0, 0}, {41 * r0, 7 * r0, 0})}};
  pm::ForceLoadSpec f;
  f.name = f.group = "end";
  f.mask = 1;
  // A ramp to `force` over 2 us, then constant: F(t) = force min(t / 2e-6, 1).
  f.force[0] = pm::TimeFunction::table({0.0, 2e-6, 1.0}, {0.0, force, force});
  s.force_loads = {f};
  return s;
}

TEST(ForceBoundary, TotalMomentumIsTheImpulseOfTheLoad) {
  const double F = 500.0; // [N]
  pm::Simulation sim = make_sim(pulled_bar(F), 0.3);
  const double dt = sim.model().dt;
  // Impulse of F over the steps taken (the kicks use F at the step ends: trapezoid).
  double impulse = 0;
  auto load = [&](double t) { return F * std::min(t / 2e-6, 1.0); };
  for (int s = 0; s < 2000; ++s) {
    const double t = sim.state().time;
    sim.step();
    impulse += 0.5 * dt * (load(t) + load(t + dt));
  }
  const auto& p = sim.state().particles;
  double px = 0, py = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double m = sim.model().motion[p.motion[i]].mass;
    px += m * p.v[0][i];
    py += m * p.v[1][i];
  }
  EXPECT_NEAR(px, impulse, 1e-9 * impulse);
  EXPECT_NEAR(py, 0.0, 1e-9 * impulse);
}

TEST(ForceBoundary, LedgerBooksTheWorkOfTheLoad) {
  pm::Simulation sim = make_sim(pulled_bar(500.0), 0.3);
  for (int s = 0; s < 3000; ++s)
    sim.step();
  const pm::EnergyLedger e = sim.energy();
  ASSERT_GT(e.work, 0.0);
  EXPECT_LT(std::abs(e.residual()), 1e-3 * e.work) << "work " << e.work << " J";
}

TEST(ForceBoundary, ForceOnAPrescribedComponentIsRefused) {
  pm::ModelSpec s = pulled_bar(1.0);
  pm::ConstraintSpec c;
  c.name = c.group = "end";
  c.mask = 1;
  s.constraints = {c};
  EXPECT_THROW(pm::build_model(s), pm::ModelError);
}

} // namespace
