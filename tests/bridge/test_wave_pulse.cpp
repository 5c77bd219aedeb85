// The predicted longitudinal wave speed against a pulse run by the engine: a smooth velocity
// ramp prescribed on the left edge of a wide hex strip; the arrival of the half-amplitude
// level is timed at two stations on the centre line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "bridge/cauchy_born.hpp"
#include "bridge/stable_step.hpp"
#include "bridge/wave_speeds.hpp"
#include "bridge_test_support.hpp"
#include "pm/shapes.hpp"
#include "pm/simulation.hpp"

namespace {

struct PulseResult {
  double predicted = 0, measured = 0;
  double rise1 = 0, rise2 = 0; // 10-90 % rise times at the two stations [s]
};

// Strip of length L x width W (in r0); ramp length ell (in r0): v(t) = v0 (1 - cos(pi t/tau))/2,
// tau = ell r0 / c_L. Stations at x1, x2 (in r0) on the centre line.
PulseResult run_pulse(double L, double W, double ell, double x1, double x2) {
  const double r0 = bt::r0;
  const bridge::LatticeMaterial m = bt::hex(7, 14, pm::BreakRule::Never);
  const double c =
      bridge::wave_speeds(bridge::elastic_stiffness(m), m.density, {1, 0, 0}).longitudinal;
  const double v0 = 0.02; // [m/s]: strain v0 / c ~ 5e-6, linear regime
  const double tau = ell * r0 / c;
  std::vector<double> tt, vv;
  for (int k = 0; k <= 200; ++k) {
    const double t = tau * k / 200.0;
    tt.push_back(t);
    vv.push_back(v0 * 0.5 * (1 - std::cos(M_PI * t / tau)));
  }
  pm::ModelSpec spec =
      bridge::single_phase_model_spec(m, pm::make_box(2, {0, 0, 0}, {L * r0, W * r0, 0}));
  spec.groups.push_back({"left", pm::make_box(2, {-r0, -r0, 0}, {0.6 * r0, (W + 1) * r0, 0})});
  pm::ConstraintSpec push;
  push.name = "ramp";
  push.group = "left";
  push.mask = 1; // x only
  push.velocity[0] = pm::TimeFunction::table(tt, vv);
  spec.constraints.push_back(push);
  pm::BuiltModel b = pm::build_model(spec);
  // Step: the bridge's stable step (equal to pm's bound), safety 0.3.
  b.model.dt = bridge::stable_step(m, 0.0, 0.3).dt;
  // Station particles: the five rows around the centre line, the particle nearest each station.
  const double h = std::sqrt(3.0) / 2 * r0;
  const auto& p0 = b.state.particles;
  const long mid = std::lround(0.5 * W * r0 / h);
  std::vector<std::size_t> st[2];
  for (int s = 0; s < 2; ++s)
    for (long row = mid - 2; row <= mid + 2; ++row) {
      std::size_t best = 0;
      double dbest = 1e300;
      for (std::size_t i = 0; i < p0.size(); ++i) {
        if (std::lround(p0.x[1][i] / h) != row)
          continue;
        const double d = std::abs(p0.x[0][i] - (s == 0 ? x1 : x2) * r0);
        if (d < dbest) {
          dbest = d;
          best = i;
        }
      }
      st[s].push_back(best);
    }
  double xs[2] = {0, 0};
  for (int s = 0; s < 2; ++s) {
    for (std::size_t i : st[s])
      xs[s] += p0.x[0][i];
    xs[s] /= double(st[s].size());
  }
  pm::Simulation sim(std::move(b.model), std::move(b.state));
  // Crossing times of 10 %, 50 %, 90 % of v0 (first upward crossing, linear interpolation).
  const double levels[3] = {0.1, 0.5, 0.9};
  std::vector<double> cross[2][3];
  for (int s = 0; s < 2; ++s)
    for (int l = 0; l < 3; ++l)
      cross[s][l].assign(st[s].size(), -1);
  std::vector<double> prev[2];
  for (int s = 0; s < 2; ++s)
    prev[s].assign(st[s].size(), 0.0);
  const double t_end = ((x2 + ell) * r0 + 0.0) / c * 1.3;
  while (sim.state().time < t_end) {
    const double t0 = sim.state().time;
    sim.step();
    const double t1 = sim.state().time;
    for (int s = 0; s < 2; ++s)
      for (std::size_t a = 0; a < st[s].size(); ++a) {
        const double v = sim.state().particles.v[0][st[s][a]] / v0;
        for (int l = 0; l < 3; ++l)
          if (cross[s][l][a] < 0 && prev[s][a] < levels[l] && v >= levels[l])
            cross[s][l][a] = t0 + (t1 - t0) * (levels[l] - prev[s][a]) / (v - prev[s][a]);
        prev[s][a] = v;
      }
  }
  auto mean = [](const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) {
      EXPECT_GT(x, 0) << "level never crossed";
      sum += x;
    }
    return sum / double(v.size());
  };
  PulseResult r;
  r.predicted = c;
  r.measured = (xs[1] - xs[0]) / (mean(cross[1][1]) - mean(cross[0][1]));
  r.rise1 = mean(cross[0][2]) - mean(cross[0][0]);
  r.rise2 = mean(cross[1][2]) - mean(cross[1][0]);
  std::printf("ramp %4.1f r0: c_L predicted %.2f m/s, measured %.2f m/s (%+.3f %%); "
              "10-90%% rise %.3f -> %.3f r0/c_L (ramp alone %.3f)\n",
              ell, c, r.measured, 100 * (r.measured / c - 1), r.rise1 * c / r0, r.rise2 * c / r0,
              ell * (std::acos(-0.8) - std::acos(0.8)) / M_PI);
  return r;
}

TEST(WavePulse, LongitudinalSpeedMatchesCauchyBorn) {
  const PulseResult r = run_pulse(240, 140, 12, 60, 180);
  EXPECT_NEAR(r.measured / r.predicted, 1.0, 0.01);
  if (std::getenv("PMFRAG_WAVE_SCAN"))
    for (double ell : {4.0, 8.0, 24.0})
      run_pulse(240, 140, ell, 60, 180);
}

} // namespace
