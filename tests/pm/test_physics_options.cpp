// The optional physics of issue 9: a turned lattice ([lattice] rotation), local non-viscous
// damping ([damping] local) and site perturbation ([heterogeneity] site_jitter): case keys,
// analytic answers, the energy ledger, thread-count independence and checkpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <omp.h>
#include <sstream>

#include "pm/case/case_file.hpp"
#include "pm/errors.hpp"
#include "pm/output/checkpoint_file.hpp"
#include "test_support.hpp"

namespace {

using namespace pmtest;

const std::string kSmall = std::string(PMFRAG_TEST_DATA_DIR) + "/cases/small_pull.toml";

std::string small_case(const std::string& from, const std::string& to) {
  std::ifstream in(kSmall);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  return text;
}

// A CaseError whose message names the key and the line it sits on (line 1-based in text).
void expect_case_error(const std::string& text, const std::string& key) {
  std::istringstream lines(text);
  std::string line;
  int at = -1;
  for (int n = 1; std::getline(lines, line); ++n)
    if (line.rfind(key + " =", 0) == 0)
      at = n;
  ASSERT_GT(at, 0) << key;
  try {
    pm::read_case_text(text, "x.toml");
    ADD_FAILURE() << "no error for " << key;
  } catch (const pm::CaseError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("x.toml:" + std::to_string(at) + ":"), std::string::npos) << msg;
    EXPECT_NE(msg.find(key), std::string::npos) << msg;
  }
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// ---- [lattice] rotation ------------------------------------------------------------------

TEST(CaseRotation, ReadBuiltAndRangeChecked) {
  const std::string key = "thickness = 0.002\n";
  const pm::CaseFile cf = pm::read_case_text(small_case(key, key + "rotation = 30.0\n"), "x.toml");
  EXPECT_EQ(cf.model.specimen.rotation_deg, 30.0);
  pm::ModelSpec spec = hex_spec(60 * r0, 40 * r0);
  const pm::BuiltModel b0 = pm::build_model(spec);
  spec.specimen.rotation_deg = cf.model.specimen.rotation_deg;
  const pm::BuiltModel b = pm::build_model(spec);
  // Same area, same density of sites (boundary rows differ).
  EXPECT_NEAR(double(b.state.particles.size()) / double(b0.state.particles.size()), 1.0, 0.04);
  EXPECT_NE(b.state.particles.x[0], b0.state.particles.x[0]);
  // Absent: exactly 0 and not written back (the resolved case stays as it was).
  EXPECT_EQ(pm::read_case_file(kSmall).model.specimen.rotation_deg, 0.0);
  expect_case_error(small_case(key, key + "rotation = 400.0\n"), "rotation");
}

// ---- [damping] local ---------------------------------------------------------------------

TEST(CaseDamping, ReadAndRangeChecked) {
  const std::string run = "[output]";
  const pm::CaseFile cf =
      pm::read_case_text(small_case(run, "[damping]\nlocal = 0.7\n\n" + run), "x.toml");
  EXPECT_EQ(cf.model.local_damping, 0.7);
  EXPECT_EQ(pm::read_case_file(kSmall).model.local_damping, 0.0);
  expect_case_error(small_case(run, "[damping]\nlocal = 1.0\n\n" + run), "local");
  expect_case_error(small_case(run, "[damping]\nlocal = -0.1\n\n" + run), "local");
}

TEST(LocalDamping, OffAddsNoForceSourceAndKeepsTheFusedKernel) {
  pm::Simulation sim = make_sim(hex_spec(10 * r0, 10 * r0));
  EXPECT_TRUE(sim.fused_kick());
  EXPECT_EQ(sim.force_sources().size(), 1u);
  pm::ModelSpec spec = hex_spec(10 * r0, 10 * r0);
  spec.local_damping = 0.5;
  pm::Simulation damped = make_sim(spec);
  EXPECT_FALSE(damped.fused_kick());
  EXPECT_EQ(damped.force_sources().back(), pm::ForceSource::LocalDamping);
}

TEST(LocalDamping, OscillatorLosesTheAnalyticFractionPerSwingAndTheLedgerCloses) {
  // One bond of stiffness k between two sites; relative coordinate u, reduced mass m/2. With
  // local damping the force is -k u (1 + alpha) while |u| grows and -k u (1 - alpha) while it
  // shrinks, so each swing out and back keeps (1 - alpha)/(1 + alpha) of the kinetic energy
  // at the equilibrium crossings.
  const double alpha = 0.3;
  pm::ModelSpec spec = hex_spec(r0 * 1.0, 0.1 * r0);
  spec.local_damping = alpha;
  pm::Simulation sim = make_sim(spec, 0.005, 0.0, [](pm::State& s) {
    s.particles.v[0][0] = -1e-3; // amplitude ~1e-9 m: harmonic
    s.particles.v[0][1] = +1e-3;
  });
  ASSERT_EQ(sim.state().particles.size(), 2u);
  const double e0 = sim.energy().initial;
  // Peak kinetic energy of each swing (between turning points).
  std::vector<double> peaks;
  double peak = 0, prev_u_dot = 1;
  double worst = 0;
  while (peaks.size() < 6) {
    sim.step();
    const auto& p = sim.state().particles;
    const double u_dot = p.v[0][1] - p.v[0][0];
    peak = std::max(peak, sim.kinetic_energy());
    if ((u_dot > 0) != (prev_u_dot > 0)) { // a turning point ends a swing
      peaks.push_back(peak);
      peak = 0;
    }
    prev_u_dot = u_dot;
    worst = std::max(worst, std::abs(sim.energy().residual()));
  }
  const double ratio = (1 - alpha) / (1 + alpha);
  for (std::size_t s = 1; s < peaks.size(); ++s)
    EXPECT_NEAR(peaks[s] / peaks[s - 1], ratio, 2e-3) << "swing " << s;
  const pm::EnergyLedger e = sim.energy();
  EXPECT_GT(e.damped, 0.9 * e0); // ratio^5 = 0.045 of it left after six swings
  EXPECT_LT(e.kinetic + e.bond, 0.1 * e0);
  // kinetic + bond + damped = initial (no boundary work): the integrator's error only.
  EXPECT_LT(worst, 2e-3 * e0);
}

pm::ModelSpec damped_lattice(double alpha) {
  // > kMinParallelItems particles, so two threads really split the loops; a strip pulled at
  // one end (boundary work) and shaken (random velocities).
  pm::ModelSpec spec = hex_spec(120 * r0, 50 * r0);
  spec.local_damping = alpha;
  spec.groups = {{"left", pm::make_box(2, {-r0, -r0, 0}, {0.5 * r0, 51 * r0, 0})},
                 {"right", pm::make_box(2, {119.5 * r0, -r0, 0}, {121 * r0, 51 * r0, 0})}};
  pm::ConstraintSpec fixed{"fixed", "left", 3, {}};
  pm::ConstraintSpec pull{"pull", "right", 1, {}};
  pull.velocity[0] = pm::TimeFunction::constant(2.0);
  spec.constraints = {fixed, pull};
  return spec;
}

TEST(LocalDamping, LatticeLedgerClosesWithBoundaryWork) {
  pm::Simulation sim = make_sim(damped_lattice(0.7), 0.3, 0.0,
                                [](pm::State& s) { random_velocities(s, 5.0, 3); });
  for (int s = 0; s < 300; ++s)
    sim.step();
  const pm::EnergyLedger e = sim.energy();
  EXPECT_GT(e.damped, 0.3 * e.initial);
  EXPECT_GT(e.work, 0.0);
  EXPECT_LT(std::abs(e.residual()), 1e-4 * (e.initial + e.work)) // measured 2e-6
      << "residual " << e.residual() << " damped " << e.damped << " work " << e.work << " initial "
      << e.initial;
  std::printf("lattice ledger: initial %.4g J, work %.4g J, damped %.4g J, residual %.3g J\n",
              e.initial, e.work, e.damped, e.residual());
}

TEST(LocalDamping, BitwiseIdenticalForOneAndTwoThreads) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    pm::Simulation sim = make_sim(damped_lattice(0.7), 0.3, 0.0,
                                  [](pm::State& s) { random_velocities(s, 5.0, 3); });
    for (int s = 0; s < 100; ++s)
      sim.step();
    return std::make_pair(sim.state().particles.x, sim.energy().damped);
  };
  const auto a = run(1), b = run(2);
  omp_set_num_threads(2);
  EXPECT_TRUE(same_bits(a.first[0], b.first[0]) && same_bits(a.first[1], b.first[1]));
  EXPECT_EQ(a.second, b.second);
}

// Snapshot -> checkpoint file -> new Simulation: continues bitwise as the uninterrupted run.
void expect_restart_bitwise(const pm::ModelSpec& spec, void (*init)(pm::State&),
                            const std::string& tag) {
  pm::Simulation a = make_sim(spec, 0.3, 0.0, init);
  for (int s = 0; s < 60; ++s)
    a.step();
  pm::CheckpointData cd;
  cd.case_toml = "# test";
  cd.simulation = a.snapshot();
  const auto dir = std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "physics_options";
  std::filesystem::create_directories(dir);
  const std::string ck = (dir / (tag + ".checkpoint.h5")).string();
  pm::write_checkpoint(ck, cd);
  pm::Simulation b = make_sim(spec, 0.3, 0.0, init);
  b.restore(pm::read_checkpoint(ck).simulation);
  for (int s = 0; s < 60; ++s) {
    a.step();
    b.step();
  }
  for (int d = 0; d < a.state().particles.dim; ++d) {
    EXPECT_TRUE(same_bits(a.state().particles.x[d], b.state().particles.x[d])) << tag;
    EXPECT_TRUE(same_bits(a.state().particles.v[d], b.state().particles.v[d])) << tag;
  }
  const pm::EnergyLedger ea = a.energy(), eb = b.energy();
  EXPECT_EQ(ea.damped, eb.damped) << tag;
  EXPECT_EQ(ea.residual(), eb.residual()) << tag;
}

TEST(LocalDamping, CheckpointRestartIsBitwise) {
  expect_restart_bitwise(damped_lattice(0.7), [](pm::State& s) { random_velocities(s, 5.0, 3); },
                         "damping");
}

} // namespace
