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
#include <sys/wait.h>

#include "case_error_support.hpp"
#include "pm/bond_forces.hpp"
#include "pm/case/case_file.hpp"
#include "pm/errors.hpp"
#include "pm/output/checkpoint_file.hpp"
#include "pm/output/run_reader.hpp"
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
  pm::Simulation sim =
      make_sim(damped_lattice(0.7), 0.3, 0.0, [](pm::State& s) { random_velocities(s, 5.0, 3); });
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
    pm::Simulation sim =
        make_sim(damped_lattice(0.7), 0.3, 0.0, [](pm::State& s) { random_velocities(s, 5.0, 3); });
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
  expect_restart_bitwise(
      damped_lattice(0.7), [](pm::State& s) { random_velocities(s, 5.0, 3); }, "damping");
}

// ---- [heterogeneity] site_jitter ---------------------------------------------------------

pm::ModelSpec jittered(pm::ModelSpec spec, double fraction, std::uint64_t seed) {
  spec.site_jitter = {fraction, seed};
  return spec;
}

TEST(CaseSiteJitter, ReadWithTheTableSeedAndRangeChecked) {
  const std::string run = "[output]";
  const pm::CaseFile cf = pm::read_case_text(
      small_case(run, "[heterogeneity]\nseed = 42\nsite_jitter = 0.05\n\n" + run), "x.toml");
  EXPECT_EQ(cf.model.site_jitter.fraction, 0.05);
  EXPECT_EQ(cf.model.site_jitter.seed, 42u);
  EXPECT_EQ(cf.model.strength_disorder.kind, pm::StrengthDisorder::Kind::None);
  expect_case_error(small_case(run, "[heterogeneity]\nseed = 1\nsite_jitter = 0.3\n\n" + run),
                    "site_jitter");
}

// site_jitter_phases: only the listed phases move; a name that is no [[phase]] is an error
// with its line.
TEST(CaseSiteJitter, PhaseListReadAndChecked) {
  const std::string run = "[output]";
  const pm::CaseFile cf = pm::read_case_text(
      small_case(run, "[heterogeneity]\nseed = 4\nsite_jitter = 0.1\nsite_jitter_phases = "
                      "[\"rock\"]\n\n" +
                          run),
      "x.toml");
  EXPECT_EQ(cf.model.site_jitter.phases, std::vector<std::string>{"rock"});
  // Listing the only phase moves every site, bitwise as without the list.
  pm::ModelSpec spec = jittered(hex_spec(20 * r0, 12 * r0), 0.1, 4);
  const pm::BuiltModel all = pm::build_model(spec);
  spec.site_jitter.phases = {spec.phases[0].name};
  EXPECT_TRUE(same_bits(pm::build_model(spec).state.particles.x[0], all.state.particles.x[0]));
  expect_case_error(small_case(run, "[heterogeneity]\nseed = 4\nsite_jitter = 0.1\n"
                                    "site_jitter_phases = [\"granite\"]\n\n" +
                                        run),
                    "site_jitter_phases");
}

TEST(SiteJitter, StressFreeAtTimeZero) {
  for (const bool bcc : {false, true}) {
    const pm::ModelSpec spec =
        jittered(bcc ? bcc_spec(8 * r0) : hex_spec(30 * r0, 20 * r0), 0.1, 7);
    pm::Simulation sim = make_sim(spec);
    const auto& p = sim.state().particles;
    double worst = 0;
    for (int d = 0; d < p.dim; ++d)
      for (double f : p.f[d])
        worst = std::max(worst, std::abs(f));
    // Round-off of F(r) - F(r_b) ~ 1e-16 of the bond force scale k r0 (~1e5 N).
    EXPECT_LT(worst, 1e-9 * k * r0) << (bcc ? "bcc" : "hex");
    EXPECT_LT(std::abs(sim.energy().bond), 1e-12 * k * r0 * r0 * double(p.size()));
    // Control: the same sites with the class rest length are far from equilibrium.
    pm::BondSlots regular = sim.state().slots;
    regular.rest_scale.clear();
    pm::Particles q = p;
    std::vector<std::uint8_t> over;
    pm::BondClassTable t = sim.model().classes;
    pm::compute_bond_forces(regular, t, q, over);
    double control = 0;
    for (int d = 0; d < q.dim; ++d)
      for (double f : q.f[d])
        control = std::max(control, std::abs(f));
    EXPECT_GT(control, 1e-3 * k * r0);
  }
}

TEST(SiteJitter, DisplacementsAreUniformInTheDiscAndReproducible) {
  const double fraction = 0.05;
  for (const bool bcc : {false, true}) {
    const pm::ModelSpec base = bcc ? bcc_spec(16 * r0) : hex_spec(80 * r0, 60 * r0);
    const pm::BuiltModel regular = pm::build_model(base);
    const pm::BuiltModel a = pm::build_model(jittered(base, fraction, 11));
    const pm::BuiltModel b = pm::build_model(jittered(base, fraction, 11));
    const pm::BuiltModel c = pm::build_model(jittered(base, fraction, 12));
    const auto& p0 = regular.state.particles;
    const auto& pa = a.state.particles;
    const int dim = p0.dim;
    const std::size_t n = p0.size();
    ASSERT_GT(n, 4000u);
    for (int d = 0; d < dim; ++d) {
      EXPECT_TRUE(same_bits(pa.x[d], b.state.particles.x[d])); // same seed: same sites
      EXPECT_FALSE(same_bits(pa.x[d], c.state.particles.x[d]));
    }
    const double R = fraction * r0;
    double mean[3] = {0, 0, 0}, m2 = 0, rmax = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double u2 = 0;
      for (int d = 0; d < dim; ++d) {
        const double u = pa.x[d][i] - p0.x[d][i];
        mean[d] += u / double(n);
        u2 += u * u;
      }
      m2 += u2 / double(n);
      rmax = std::max(rmax, std::sqrt(u2));
    }
    // Uniform in the disc (ball) of radius R: E|u|^2 = R^2 d/(d+2), each component has
    // variance R^2/(d+2), max |u| <= R and close to it.
    const double var1 = R * R / (dim + 2);
    for (int d = 0; d < dim; ++d)
      EXPECT_LT(std::abs(mean[d]), 4 * std::sqrt(var1 / double(n)));
    EXPECT_NEAR(m2 / (R * R * dim / (dim + 2.0)), 1.0, 0.05);
    EXPECT_LE(rmax, R * (1 + 1e-12));
    EXPECT_GT(rmax, 0.98 * R);
    // Every bond's rest length is its initial length; the break length scales with it.
    const pm::BondSlots& s = a.state.slots;
    const auto& cls = a.model.classes.classes;
    for (std::size_t i = 0; i < n; ++i)
      for (int k2 = 0; k2 < s.stride; ++k2) {
        const std::size_t at = s.slot(i, k2);
        const int cl = s.bond_class[at];
        if (cl == 0)
          continue;
        const double len = pm::norm(pa.position(i) - pa.position(s.neighbour[at]));
        EXPECT_NEAR(s.rest_scale[at] * cls[cl].rest_length, len, 1e-15);
      }
  }
}

TEST(SiteJitter, BreakLengthScalesWithTheRestLength) {
  const pm::ModelSpec spec =
      jittered(hex_spec(20 * r0, 20 * r0, 7, 14, pm::BreakRule::PeakForce), 0.1, 3);
  const pm::BuiltModel unjittered =
      pm::build_model(hex_spec(20 * r0, 20 * r0, 7, 14, pm::BreakRule::PeakForce));
  const double rb = unjittered.model.classes.classes[1].break_length;
  const pm::BuiltModel b = pm::build_model(spec);
  const pm::BondSlots& s = b.state.slots;
  double shortest = 1e300;
  for (std::size_t at = 0; at < s.bond_class.size(); ++at)
    if (s.bond_class[at]) {
      EXPECT_NEAR(std::sqrt(s.break2[at]), s.rest_scale[at] * rb, 1e-15);
      shortest = std::min(shortest, std::sqrt(s.break2[at]));
    }
  // The class keeps its length: the kernel's pre-filter compares r / s with it.
  EXPECT_EQ(b.model.classes.classes[1].break_length, rb);
  EXPECT_LT(shortest, 0.95 * rb);
  // With strength disorder as well: each bond's stretch is scattered about its own rest
  // length, and the class's (pre-filter) length is the smallest r_break(bond) / s.
  pm::ModelSpec both = spec;
  both.strength_disorder.kind = pm::StrengthDisorder::Kind::Weibull;
  both.strength_disorder.weibull_modulus = 6;
  both.strength_disorder.seed = 5;
  const pm::BuiltModel w = pm::build_model(both);
  const pm::BondSlots& sw = w.state.slots;
  double smallest = 1e300, mean_stretch = 0;
  std::size_t count = 0;
  for (std::size_t at = 0; at < sw.bond_class.size(); ++at)
    if (sw.bond_class[at]) {
      const double rest = sw.rest_scale[at] * w.model.classes.classes[1].rest_length;
      smallest = std::min(smallest, std::sqrt(sw.break2[at]) / sw.rest_scale[at]);
      mean_stretch += std::sqrt(sw.break2[at]) / rest - 1.0;
      ++count;
    }
  EXPECT_EQ(w.model.classes.classes[1].break_length, smallest);
  // Mean factor 1 (Weibull with lambda = 1/Gamma(1 + 1/m)): mean stretch = the class's.
  const double eps = rb / unjittered.model.classes.classes[1].rest_length - 1.0;
  EXPECT_NEAR(mean_stretch / double(count) / eps, 1.0, 0.05);
}

TEST(SiteJitter, KernelMatchesTheScaledLawBondByBond) {
  // F_b(r) = s F_c(r/s) from PowerLaw, summed per particle, against the kernel (fixed
  // exponents: the explicit-SIMD path in a native build) after the lattice has moved.
  pm::Simulation sim = make_sim(jittered(hex_spec(40 * r0, 30 * r0), 0.1, 5), 0.3, 0.0,
                                [](pm::State& st) { random_velocities(st, 50.0, 9); });
  for (int st = 0; st < 30; ++st)
    sim.step();
  const auto& p = sim.state().particles;
  const auto& s = sim.state().slots;
  const pm::BondClass& c = sim.model().classes.classes[1];
  pm::Particles q = p;
  std::vector<std::uint8_t> over;
  pm::compute_bond_forces(s, sim.model().classes, q, over);
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    pm::Vec3 f{0, 0, 0};
    for (int kk = 0; kk < s.stride; ++kk) {
      const std::size_t at = s.slot(i, kk);
      if (!s.bond_class[at])
        continue;
      const pm::Vec3 dx = p.position(i) - p.position(s.neighbour[at]);
      const double r = pm::norm(dx), sc = s.rest_scale[at];
      const double F = sc * c.law.force(r / sc); // > 0 repulsive
      for (int d = 0; d < 2; ++d)
        f[d] += F * dx[d] / r;
    }
    for (int d = 0; d < 2; ++d) {
      worst = std::max(worst, std::abs(f[d] - q.f[d][i]));
      scale = std::max(scale, std::abs(f[d]));
    }
  }
  EXPECT_GT(scale, 1e-3 * k * r0); // the lattice is really strained
  EXPECT_LT(worst, 1e-9 * scale);
}

TEST(SiteJitter, EnergyIsConservedAndFractureBooksTheBondsOwnEnergy) {
  // The ledger with fracture closes to the O(dt) per break the regular lattice shows (a break
  // removes the bond force within a step); a wrong per-bond energy at break (s^2 U_c(r/s)
  // relative to the bond's own rest) would leave the rest energy of every broken bond.
  auto residual = [](double fraction, std::uint64_t& breaks) {
    pm::ModelSpec spec =
        jittered(hex_spec(40 * r0, 30 * r0, 7, 14, pm::BreakRule::PeakForce), fraction, 2);
    pm::Simulation sim =
        make_sim(spec, 0.2, 0.0, [](pm::State& st) { random_velocities(st, 150.0, 4); });
    for (int st = 0; st < 400; ++st)
      sim.step();
    breaks = sim.state().broken_bonds;
    // Every break happened past the bond's own break length (peak stretch 2^(1/7)) and
    // within the step it was crossed (stretch rate ~ v dt / r0 is small).
    for (const pm::BreakEvent& ev : sim.take_break_events()) {
      EXPECT_GT(ev.stretch, std::pow(2.0, 1.0 / 7.0));
      EXPECT_LT(ev.stretch, std::pow(2.0, 1.0 / 7.0) + 0.02);
    }
    const pm::EnergyLedger e = sim.energy();
    return e.residual() / e.initial;
  };
  std::uint64_t b0 = 0, b1 = 0;
  const double r0_ = residual(0.0, b0), r1 = residual(0.05, b1);
  std::printf("regular: %llu breaks, residual %.3g of initial; jittered: %llu, %.3g\n",
              (unsigned long long)b0, r0_, (unsigned long long)b1, r1);
  EXPECT_GT(b1, 10u);
  EXPECT_LT(std::abs(r1), 3 * std::abs(r0_) + 1e-3);
  // Without fracture it is the integrator's error only, as on the regular lattice.
  auto unbroken = [](double fraction) {
    pm::Simulation sim = make_sim(jittered(hex_spec(40 * r0, 30 * r0), fraction, 2), 0.2, 0.0,
                                  [](pm::State& st) { random_velocities(st, 20.0, 4); });
    for (int st = 0; st < 400; ++st)
      sim.step();
    return std::abs(sim.energy().residual()) / sim.energy().initial;
  };
  const double u0 = unbroken(0.0), u1 = unbroken(0.05);
  std::printf("unbroken: regular residual %.3g, jittered %.3g of initial\n", u0, u1);
  EXPECT_LT(u1, 1.2 * u0 + 1e-6); // Verlet at 0.2 of the bound: ~5e-3 either way
}

TEST(SiteJitter, CheckpointRestartIsBitwise) {
  expect_restart_bitwise(
      jittered(hex_spec(120 * r0, 50 * r0, 7, 14, pm::BreakRule::PeakForce), 0.05, 8),
      [](pm::State& st) { random_velocities(st, 300.0, 4); }, "jitter");
}

TEST(SiteJitter, BitwiseIdenticalForOneAndTwoThreads) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    pm::Simulation sim =
        make_sim(jittered(hex_spec(120 * r0, 50 * r0, 7, 14, pm::BreakRule::PeakForce), 0.05, 8),
                 0.2, 0.0, [](pm::State& st) { random_velocities(st, 300.0, 11); });
    for (int st = 0; st < 150; ++st)
      sim.step();
    return std::make_pair(sim.state().particles.x, sim.state().broken_bonds);
  };
  const auto a = run(1), b = run(2);
  omp_set_num_threads(2);
  EXPECT_GT(a.second, 0u);
  EXPECT_EQ(a.second, b.second);
  EXPECT_TRUE(same_bits(a.first[0], b.first[0]) && same_bits(a.first[1], b.first[1]));
}

// ---- All three through the command line: run, checkpoint, restart on another thread count --

TEST(PhysicsOptionsCli, RestartWithRotationDampingAndJitterIsBitwise) {
  const auto dir = std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "physics_options_cli";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string text = small_case("thickness = 0.002\n", "thickness = 0.002\nrotation = 15.0\n");
  text.replace(text.find("[output]"), 8,
               "[damping]\nlocal = 0.7\n\n[heterogeneity]\nseed = 3\nsite_jitter = 0.05\n\n"
               "[output]");
  // Wider end groups: the turned lattice's sites near the ends are not on a vertical line.
  text.replace(text.find("hi = [0.001, 0.021]"), 19, "hi = [0.004, 0.030]");
  text.replace(text.find("lo = [0.059, -0.001]"), 20, "lo = [0.054, -0.001]");
  const std::string c = (dir / "opts.toml").string();
  std::ofstream(c) << text;
  auto pmfrag = [&](const std::string& args) {
    const std::string cmd = std::string(PMFRAG_EXE) + " " + args + " --no-progress > " +
                            (dir / "log.txt").string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  const std::string d = dir.string();
  ASSERT_EQ(pmfrag("run " + c + " --out " + d + "/a --threads 2"), 0);
  ASSERT_EQ(pmfrag("run " + c + " --out " + d + "/b --threads 2 --checkpoint-every 1.1e-5"), 0);
  const std::string ck = d + "/b/small_pull.checkpoint.h5";
  const pm::CheckpointData data = pm::read_checkpoint(ck);
  EXPECT_FALSE(data.simulation.damping_force.empty());
  EXPECT_FALSE(data.simulation.state.slots.rest_scale.empty());
  EXPECT_GT(data.simulation.state.damped_energy, 0.0);
  ASSERT_EQ(pmfrag("run --restart " + ck + " --out " + d + "/c --threads 1"), 0);
  const pm::RunReader a(d + "/a/small_pull.h5");
  const pm::RunReader r(d + "/c/small_pull_from_step" + std::to_string(data.simulation.state.step) +
                        ".h5");
  const pm::FrameRecord fa = a.frame(a.frames().size() - 1), fr = r.frame(r.frames().size() - 1);
  EXPECT_EQ(fa.step, fr.step);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(fa.positions[k], fr.positions[k]);
    EXPECT_EQ(fa.velocities[k], fr.velocities[k]);
    EXPECT_EQ(fa.forces[k], fr.forces[k]);
  }
  const pm::SeriesRecord sa = a.series(), sr = r.series();
  ASSERT_GT(sr.rows, 0u);
  for (std::size_t col = 0; col < sa.columns.size(); ++col)
    EXPECT_EQ(sa.at(sa.rows - 1, col), sr.at(sr.rows - 1, col)) << sa.columns[col];
}

} // namespace
