// Dynamics against analytic answers and conservation laws.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <omp.h>

#include "test_support.hpp"

namespace {

using namespace pmtest;

TEST(Dynamics, TwoParticlesOscillateWithHarmonicPeriod) {
  // A box holding two sites of row 0: one bond of stiffness k; reduced mass mu = m/2.
  pm::ModelSpec spec = hex_spec(r0 * 1.0, 0.1 * r0);
  pm::Simulation sim = make_sim(spec, 0.01, 0.0, [](pm::State& s) {
    s.particles.v[0][0] = -1e-3; // small amplitude: A = v/omega ~ 1e-9 m << r0
    s.particles.v[0][1] = +1e-3;
  });
  ASSERT_EQ(sim.state().particles.size(), 2u);
  const double m = sim.model().motion[0].mass;
  const double period = 2 * M_PI * std::sqrt(0.5 * m / k);
  // Measure the period from successive upward zero crossings of the relative velocity.
  std::vector<double> crossings;
  double prev = sim.state().particles.v[0][1] - sim.state().particles.v[0][0];
  while (crossings.size() < 6) {
    const double t0 = sim.state().time;
    sim.step();
    const double cur = sim.state().particles.v[0][1] - sim.state().particles.v[0][0];
    if (prev < 0 && cur >= 0)
      crossings.push_back(t0 + (sim.state().time - t0) * (-prev) / (cur - prev));
    prev = cur;
  }
  const double measured = (crossings.back() - crossings.front()) / (double(crossings.size() - 1));
  EXPECT_NEAR(measured / period, 1.0, 1e-4);
}

TEST(Dynamics, PerfectLatticeAtRestStaysAtRest) {
  pm::Simulation sim = make_sim(hex_spec(30 * r0, 30 * r0));
  for (int s = 0; s < 2000; ++s)
    sim.step();
  const auto& p = sim.state().particles;
  double vmax = 0;
  for (int d = 0; d < 2; ++d)
    for (double v : p.v[d])
      vmax = std::max(vmax, std::abs(v));
  // Round-off in the lattice positions leaves forces ~1e-16 k r0; nothing may grow.
  EXPECT_LT(vmax, 1e-9);
}

double total_energy(const pm::Simulation& sim) {
  const pm::EnergyLedger e = sim.energy();
  return e.kinetic + e.bond + e.contact;
}

TEST(Dynamics, IntactLatticeConservesEnergyAndMomentum) {
  for (auto spec : {hex_spec(40 * r0, 40 * r0), bcc_spec(8 * r0)}) {
    pm::Simulation sim =
        make_sim(spec, 0.1, 0.0, [](pm::State& s) { random_velocities(s, 1.0, 7); });
    const double e0 = total_energy(sim);
    const auto& p = sim.state().particles;
    auto momentum = [&](int d) {
      double m = 0;
      for (std::size_t i = 0; i < p.size(); ++i)
        m += sim.model().motion[p.motion[i]].mass * p.v[d][i];
      return m;
    };
    const double m_scale = sim.model().motion[0].mass * 1.0 * std::sqrt(double(p.size()));
    // Velocity Verlet conserves a shadow energy; the measured energy carries a bounded
    // O((omega dt)^2) offset that settles while kinetic and potential energy equipartition.
    // The drift is the change of the window-mean energy after that, over 1e4 steps.
    auto window_mean = [&](int steps) {
      double sum = 0;
      for (int s = 0; s < steps; ++s) {
        sim.step();
        sum += total_energy(sim);
      }
      return sum / steps;
    };
    for (int s = 0; s < 2000; ++s)
      sim.step();
    const double first = window_mean(1000);
    for (int s = 0; s < 8000; ++s)
      sim.step();
    const double last = window_mean(1000);
    std::printf("dim %d: E0 %.9e first-window %.9e last-window %.9e drift %.3e\n", p.dim, e0, first,
                last, (last - first) / e0);
    EXPECT_LT(std::abs(last - first) / e0, 1e-6) << "dim " << p.dim;
    EXPECT_LT(std::abs(first - e0) / e0, 1e-2) << "offset from the initial energy";
    for (int d = 0; d < p.dim; ++d)
      EXPECT_LT(std::abs(momentum(d)), 1e-10 * m_scale);
  }
}

TEST(Dynamics, TimeReversible) {
  pm::Simulation sim = make_sim(hex_spec(20 * r0, 20 * r0), 0.2, 0.0,
                                [](pm::State& s) { random_velocities(s, 5.0, 3); });
  const auto x0 = sim.state().particles.x;
  for (int s = 0; s < 500; ++s)
    sim.step();
  auto& p = sim.mutable_state().particles;
  for (int d = 0; d < 2; ++d)
    for (double& v : p.v[d])
      v = -v;
  for (int s = 0; s < 500; ++s)
    sim.step();
  double err = 0;
  for (int d = 0; d < 2; ++d)
    for (std::size_t i = 0; i < p.size(); ++i)
      err = std::max(err, std::abs(p.x[d][i] - x0[d][i]));
  EXPECT_LT(err, 1e-12 * r0 * 1e3); // round-off only
}

TEST(Dynamics, BitwiseIdenticalForOneAndTwoThreads) {
  // Both kernel paths: the fused bond pass (contacts off) and bonds then contacts.
  for (const bool contacts : {false, true}) {
    auto run = [contacts](int threads) {
      omp_set_num_threads(threads);
      // Large enough (> kMinParallelItems particles) that the loops really run on 2 threads.
      pm::ModelSpec spec = hex_spec(120 * r0, 50 * r0, 7, 14, pm::BreakRule::PeakForce);
      if (contacts) {
        spec.contacts.mode = pm::ContactMode::Dynamic;
        spec.contacts.law = {0.5 * r0, k};
        spec.contacts.skin = 0.3 * r0;
      }
      pm::Simulation sim =
          make_sim(spec, 0.2, 0.0, [](pm::State& s) { random_velocities(s, 300.0, 11); });
      for (int s = 0; s < 800; ++s)
        sim.step();
      return std::make_pair(sim.state().particles.x, sim.state().broken_bonds);
    };
    const auto a = run(1);
    const auto b = run(2);
    omp_set_num_threads(2);
    EXPECT_GT(a.second, 0u) << "the run should break bonds";
    EXPECT_EQ(a.second, b.second);
    for (int d = 0; d < 2; ++d) {
      ASSERT_EQ(a.first[d].size(), b.first[d].size());
      EXPECT_EQ(
          0, std::memcmp(a.first[d].data(), b.first[d].data(), a.first[d].size() * sizeof(double)))
          << "contacts " << contacts;
    }
  }
}

} // namespace
