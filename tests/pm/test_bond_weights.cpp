// Disordered-network support in the engine (issue 16): per-bond stiffness weights w
// (BondSlots::stiffness_scale) with per-bond rest-length scales s (rest_scale), and
// per-particle masses (Model::mass_scale). The bond law is F_b(r) = w s F_c(r / s), energy
// w s^2 (U_c(r / s) - U_c(r_c)); m_i = class mass * mass_scale[i]. Checked against finite
// differences, closed forms, conservation laws, thread counts and the checkpoint round trip.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

#include "pm/bond_forces.hpp"
#include "pm/errors.hpp"
#include "pm/fracture.hpp"
#include "pm/heterogeneity.hpp"
#include "pm/output/checkpoint_file.hpp"
#include "pm/output/run_reader.hpp"
#include "pm/output/run_writer.hpp"
#include "pm/run/run_fragments.hpp"
#include "test_support.hpp"

namespace {

using namespace pmtest;

const std::string kOut =
    (std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "bond_weights_tests").string();

// Random s in [s_lo, s_hi] and w in [0.5, 2] on every bond (both slots of a bond get the same
// values, padding 1).
void random_scales(pm::BondSlots& s, std::size_t n, unsigned seed, double s_lo = 0.8,
                   double s_hi = 1.2) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> us(s_lo, s_hi), uw(0.5, 2.0);
  s.rest_scale.assign(s.neighbour.size(), 1.0);
  s.stiffness_scale.assign(s.neighbour.size(), 1.0);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < s.stride; ++k) {
      const std::size_t a = s.slot(i, k);
      const std::uint32_t j = s.neighbour[a];
      if (!s.intact(a) || j < i)
        continue;
      const std::size_t b = s.partner_slot(i, j);
      s.rest_scale[a] = s.rest_scale[b] = us(g);
      s.stiffness_scale[a] = s.stiffness_scale[b] = uw(g);
    }
}

// Moves every site by up to `fraction` r0 and sets each bond's rest scale to its new length:
// a stress-free disordered network (what site jitter and random networks give), then random w.
void stress_free_disorder(pm::BuiltModel& b, double fraction, unsigned seed) {
  pm::Particles& p = b.state.particles;
  pm::BondSlots& s = b.state.slots;
  const std::size_t n = p.size();
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-fraction * r0, fraction * r0);
  for (int d = 0; d < p.dim; ++d)
    for (double& x : p.x[d])
      x += u(g);
  random_scales(s, n, seed + 1);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < s.stride; ++k) {
      const std::size_t a = s.slot(i, k);
      const std::uint32_t j = s.neighbour[a];
      if (!s.intact(a) || j < i)
        continue;
      double r2 = 0;
      for (int d = 0; d < p.dim; ++d)
        r2 += (p.x[d][i] - p.x[d][j]) * (p.x[d][i] - p.x[d][j]);
      const double sc = std::sqrt(r2) / b.model.classes.classes[s.bond_class[a]].rest_length;
      s.rest_scale[a] = s.rest_scale[s.partner_slot(i, j)] = sc;
    }
}

void random_mass_scale(pm::Model& m, std::size_t n, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  m.mass_scale.resize(n);
  for (double& x : m.mass_scale)
    x = u(g);
}

// Velocities of zero total momentum with the particles' own masses.
void random_momentum_free_velocities(const pm::Model& m, pm::State& s, double v_rms,
                                     unsigned seed) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> nd(0.0, v_rms);
  pm::Particles& p = s.particles;
  for (int d = 0; d < p.dim; ++d) {
    double P = 0, M = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.v[d][i] = nd(g);
      P += pm::particle_mass(m, p, i) * p.v[d][i];
      M += pm::particle_mass(m, p, i);
    }
    for (double& v : p.v[d])
      v -= P / M;
  }
}

double momentum(const pm::Simulation& sim, int d) {
  const pm::Particles& p = sim.state().particles;
  double P = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    P += pm::particle_mass(sim.model(), p, i) * p.v[d][i];
  return P;
}

std::vector<pm::ModelSpec> small_models() {
  return {hex_spec(14 * r0, 12 * r0), bcc_spec(5 * r0)};
}

// f = -grad(bond_energy), by central differences on a sample of particles.
TEST(BondWeights, ForcesAreMinusTheEnergyGradient) {
  for (const pm::ModelSpec& spec : small_models()) {
    pm::BuiltModel b = pm::build_model(spec);
    b.model.classes.finalize();
    pm::Particles& p = b.state.particles;
    const std::size_t n = p.size();
    random_scales(b.state.slots, n, 3);
    std::mt19937_64 g(9);
    std::uniform_real_distribution<double> u(-0.02 * r0, 0.02 * r0);
    for (int d = 0; d < p.dim; ++d)
      for (double& x : p.x[d])
        x += u(g);
    std::vector<std::uint8_t> over;
    pm::compute_bond_forces(b.state.slots, b.model.classes, p, over);
    const pm::Particles f = p;
    const double h = 1e-5 * r0;
    double worst = 0;
    for (std::size_t i = 0; i < n; i += 7) {
      double fn = 0;
      for (int d = 0; d < p.dim; ++d)
        fn += f.f[d][i] * f.f[d][i];
      const double scale = std::max(std::sqrt(fn), 1e-3 * k * r0);
      for (int d = 0; d < p.dim; ++d) {
        const double x0 = p.x[d][i];
        p.x[d][i] = x0 + h;
        const double ep = pm::bond_energy(b.state.slots, b.model.classes, p);
        p.x[d][i] = x0 - h;
        const double em = pm::bond_energy(b.state.slots, b.model.classes, p);
        p.x[d][i] = x0;
        const double fd = -(ep - em) / (2 * h);
        worst = std::max(worst, std::abs(f.f[d][i] - fd) / scale);
        ASSERT_NEAR(f.f[d][i], fd, 1e-6 * scale)
            << "dim " << p.dim << " particle " << i << " c " << d;
      }
    }
    std::printf("dim %d: max |f + dU/dx| / |f| = %.2e\n", p.dim, worst);
  }
}

// One bond of class c between i and j, every other bond removed, j at distance r from i
// along the bond's initial direction. Returns the kernel's tension -F_b(r) (> 0 stretched)
// seen at i.
struct OneBond {
  pm::BuiltModel b;
  std::size_t i = 0, j = 0, slot = 0, partner = 0;
  double e[3] = {0, 0, 0};
  explicit OneBond(const pm::ModelSpec& spec, int shell_slot) : b(pm::build_model(spec)) {
    b.model.classes.finalize();
    pm::BondSlots& s = b.state.slots;
    const pm::Particles& p = b.state.particles;
    i = p.size() / 2;
    slot = s.slot(i, shell_slot);
    j = s.neighbour[slot];
    partner = s.partner_slot(i, j);
    double r = 0;
    for (int d = 0; d < p.dim; ++d) {
      e[d] = p.x[d][j] - p.x[d][i];
      r += e[d] * e[d];
    }
    for (int d = 0; d < p.dim; ++d)
      e[d] /= std::sqrt(r);
    for (std::size_t a = 0; a < s.bond_class.size(); ++a)
      if (a != slot && a != partner)
        s.bond_class[a] = 0;
    s.rest_scale.assign(s.neighbour.size(), 1.0);
    s.stiffness_scale.assign(s.neighbour.size(), 1.0);
  }
  const pm::BondClass& cls() { return b.model.classes.classes[b.state.slots.bond_class[slot]]; }
  void set(double sc, double w) {
    pm::BondSlots& s = b.state.slots;
    s.rest_scale[slot] = s.rest_scale[partner] = sc;
    s.stiffness_scale[slot] = s.stiffness_scale[partner] = w;
  }
  void place(double r) {
    pm::Particles& p = b.state.particles;
    for (int d = 0; d < p.dim; ++d)
      p.x[d][j] = p.x[d][i] + r * e[d];
  }
  double tension(double r) {
    place(r);
    std::vector<std::uint8_t> over;
    pm::compute_bond_forces(b.state.slots, b.model.classes, b.state.particles, over);
    double t = 0; // f_i = F/r (x_i - x_j) = -F e: tension along e
    for (int d = 0; d < b.state.particles.dim; ++d)
      t += b.state.particles.f[d][i] * e[d];
    return t;
  }
};

// Rest length s r_c (zero force), stiffness w k_c at rest (FD), peak w s F_peak at s r_peak,
// energy w s^2 (U_c(r/s) - U_c(r_c)), and the energy a breaking bond carries off.
TEST(BondWeights, OneBondHasTheScaledLaw) {
  struct Case {
    pm::ModelSpec spec;
    int slot;
  };
  pm::ModelSpec hex = hex_spec(10 * r0, 10 * r0, 7, 14, pm::BreakRule::PeakForce);
  pm::ModelSpec bcc = bcc_spec(4 * r0);
  bcc.bond_types[0].rule = pm::BreakRule::PeakForce;
  for (Case c : {Case{hex, 0}, Case{bcc, 0}, Case{bcc, 9}}) { // bcc slot 9: next-nearest
    OneBond ob(c.spec, c.slot);
    const pm::BondClass cl = ob.cls();
    const double kc = cl.law.stiffness(cl.rest_length);
    for (auto [sc, w] : {std::pair{1.0, 1.0}, {0.83, 1.7}, {1.17, 0.55}}) {
      ob.set(sc, w);
      const double rest = sc * cl.rest_length;
      EXPECT_LT(std::abs(ob.tension(rest)), 1e-12 * w * kc * rest) << sc << " " << w;
      const double dr = 1e-6 * rest;
      const double kfd = (ob.tension(rest + dr) - ob.tension(rest - dr)) / (2 * dr);
      EXPECT_NEAR(kfd, w * kc, 1e-6 * w * kc) << "stiffness at rest, s " << sc << " w " << w;
      const double rp = sc * cl.law.peak_distance();
      EXPECT_NEAR(ob.tension(rp), w * sc * cl.law.peak_force(),
                  1e-12 * w * sc * cl.law.peak_force());
      // Energy of the bond at 1.05 s r_c: the closed form, and what fracture books for it.
      const double r = 1.05 * rest;
      ob.place(r);
      const double U = pm::bond_energy(ob.b.state.slots, ob.b.model.classes, ob.b.state.particles);
      const double U_ref =
          w * sc * sc * (cl.law.potential(r / sc) - cl.law.potential(cl.rest_length));
      EXPECT_NEAR(U, U_ref, 1e-12 * std::abs(U_ref));
      // Break it at a per-bond length s 1.04 r_c below r (the class's length in rho units,
      // the kernel's pre-filter, the same 1.04 r_c).
      pm::BondSlots s = ob.b.state.slots;
      pm::BondClassTable t = ob.b.model.classes;
      t.classes[s.bond_class[ob.slot]].break_length = 1.04 * cl.rest_length;
      t.finalize();
      s.break2.assign(s.neighbour.size(), 1e300);
      s.break2[ob.slot] = s.break2[ob.partner] = std::pow(1.04 * rest, 2);
      std::vector<std::uint8_t> over;
      pm::Particles p = ob.b.state.particles;
      pm::compute_bond_forces(s, t, p, over);
      std::vector<pm::BreakEvent> events;
      const double released = pm::break_overstretched_bonds(s, t, p, over, 0.0, 1, events);
      ASSERT_EQ(events.size(), 1u);
      EXPECT_NEAR(released, U, 1e-12 * std::abs(U));
      EXPECT_NEAR(events[0].stretch, 1.05, 1e-12);
      EXPECT_EQ(pm::bond_energy(s, t, p), 0.0);
    }
  }
}

// Strength disorder on a network with s and w: the break lengths are by length, s r_rest
// (1 + eps f), the same with and without w; the class's pre-filter length stays the smallest
// r_break / s, so a bond stretched past its own length is found and broken with w present.
TEST(BondWeights, StrengthDisorderIsByLengthWithWeights) {
  for (pm::ModelSpec spec : small_models()) {
    spec.bond_types[0].rule = pm::BreakRule::PeakForce;
    pm::BuiltModel plain = pm::build_model(spec);
    stress_free_disorder(plain, 0.05, 71);
    pm::BuiltModel weighted = plain;
    plain.state.slots.stiffness_scale.clear();
    const pm::StrengthDisorder d{pm::StrengthDisorder::Kind::Weibull, 4.0, 0.0, 72};
    pm::apply_strength_disorder(d, plain.model, plain.state);
    pm::apply_strength_disorder(d, weighted.model, weighted.state);
    ASSERT_FALSE(weighted.state.slots.stiffness_scale.empty());
    EXPECT_EQ(weighted.state.slots.break2, plain.state.slots.break2);
    const pm::BondSlots& s = weighted.state.slots;
    auto& t = weighted.model.classes;
    t.finalize();
    for (std::size_t a = 0; a < s.bond_class.size(); ++a)
      if (s.intact(a)) {
        ASSERT_LE(t.break2[s.bond_class[a]], s.break2[a] / (s.scale(a) * s.scale(a)) * (1 + 1e-12));
      }
    // Pull one bond to 1.001 of its own break length: the step's check breaks exactly it.
    pm::Particles& p = weighted.state.particles;
    const std::size_t i = p.size() / 2;
    int kk = 0;
    while (!s.intact(s.slot(i, kk)))
      ++kk;
    const std::size_t a = s.slot(i, kk), j = s.neighbour[a];
    ASSERT_LT(s.break2[a], 1e200);
    double e[3] = {0, 0, 0}, r = 0;
    for (int c = 0; c < p.dim; ++c) {
      e[c] = p.x[c][j] - p.x[c][i];
      r += e[c] * e[c];
    }
    r = std::sqrt(r);
    const double target = 1.001 * std::sqrt(s.break2[a]);
    for (int c = 0; c < p.dim; ++c)
      p.x[c][j] = p.x[c][i] + e[c] / r * target;
    std::vector<std::uint8_t> over;
    pm::compute_bond_forces(s, t, p, over);
    std::vector<pm::BreakEvent> events;
    pm::break_overstretched_bonds(weighted.state.slots, t, p, over, 0.0, 1, events);
    bool found = false;
    for (const pm::BreakEvent& ev : events)
      found |= (ev.i == std::min(i, j) && ev.j == std::max(i, j));
    EXPECT_TRUE(found) << "the bond pulled past its own break length breaks";
  }
}

// A stress-free disordered network with random w has zero net force to round-off.
TEST(BondWeights, StressFreeNetworkHasNoForce) {
  for (const pm::ModelSpec& spec : small_models()) {
    pm::BuiltModel b = pm::build_model(spec);
    b.model.classes.finalize();
    stress_free_disorder(b, 0.08, 21);
    std::vector<std::uint8_t> over;
    pm::compute_bond_forces(b.state.slots, b.model.classes, b.state.particles, over);
    double worst = 0;
    for (int d = 0; d < b.state.particles.dim; ++d)
      for (double f : b.state.particles.f[d])
        worst = std::max(worst, std::abs(f));
    EXPECT_LT(worst, 1e-10 * k * r0) << "dim " << b.state.particles.dim;
  }
}

// Gershgorin: omega_max^2 = max 2 sum w k / m, so w x4 halves the bound, m x4 doubles it.
TEST(BondWeights, StableStepScalesWithWeightsAndMasses) {
  for (const pm::ModelSpec& spec : small_models()) {
    pm::BuiltModel b = pm::build_model(spec);
    const pm::BondSlots& s = b.state.slots;
    const pm::Particles& p = b.state.particles;
    const auto bound = [&](const pm::BondSlots& sl, const std::vector<double>& ms) {
      return pm::stable_time_step(sl, b.model.classes, p, b.model.motion, ms, 0.1, 0.0).bound;
    };
    const double b0 = bound(s, {});
    pm::BondSlots w4 = s;
    w4.stiffness_scale.assign(s.neighbour.size(), 4.0);
    EXPECT_NEAR(bound(w4, {}), b0 / 2, 1e-14 * b0);
    EXPECT_NEAR(bound(s, std::vector<double>(p.size(), 4.0)), 2 * b0, 1e-14 * b0);
    // Unit scales: bitwise the bound without them.
    pm::BondSlots w1 = s;
    w1.stiffness_scale.assign(s.neighbour.size(), 1.0);
    EXPECT_EQ(bound(w1, std::vector<double>(p.size(), 1.0)), b0);
    // Random scales: the bound is the one particle's formula, checked independently.
    pm::BondSlots wr = s;
    random_scales(wr, p.size(), 5);
    std::vector<double> ms(p.size());
    std::mt19937_64 g(4);
    for (double& x : ms)
      x = std::uniform_real_distribution<double>(0.5, 2.0)(g);
    double w2 = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      double ks = 0;
      for (int kk = 0; kk < wr.stride; ++kk) {
        const std::size_t a = wr.slot(i, kk);
        if (wr.intact(a)) {
          const pm::BondClass& c = b.model.classes.classes[wr.bond_class[a]];
          ks += wr.stiffness_scale[a] * c.law.stiffness(0.9 * c.rest_length);
        }
      }
      w2 = std::max(w2, 2 * ks / (b.model.motion[p.motion[i]].mass * ms[i]));
    }
    EXPECT_NEAR(bound(wr, ms), 2 / std::sqrt(w2), 1e-12 * b0);
  }
}

// A short NVE run of a disordered network with random w and masses: the energy ledger
// closes like the regular lattice's, and the momentum (with the particles' own masses) is
// conserved to round-off, in the fused step (bonds only) and the general one (contacts on).
TEST(BondWeights, NveRunConservesEnergyAndMomentum) {
  for (const pm::ModelSpec& base : small_models())
    for (const bool contacts : {false, true}) {
      auto run = [&](bool disordered) {
        pm::ModelSpec spec = base;
        if (contacts) { // never active (activation far below the spacing): only the path changes
          spec.contacts.mode = pm::ContactMode::Dynamic;
          spec.contacts.law = {0.3 * r0, k};
          spec.contacts.skin = 0.3 * r0;
        }
        pm::BuiltModel b = pm::build_model(spec);
        const std::size_t n = b.state.particles.size();
        if (disordered) {
          stress_free_disorder(b, 0.08, 31);
          random_mass_scale(b.model, n, 32);
        }
        random_momentum_free_velocities(b.model, b.state, 1.0, 33);
        pm::TimeStepSpec ts;
        ts.safety = 0.2;
        b.model.dt = pm::choose_time_step(b.model, b.state, ts).dt;
        pm::Simulation sim(std::move(b.model), std::move(b.state));
        EXPECT_EQ(sim.fused_kick(), !contacts);
        const double e0 = sim.energy().initial;
        double P0[3], Pscale = 0;
        for (int d = 0; d < sim.state().particles.dim; ++d) {
          P0[d] = momentum(sim, d);
          for (std::size_t i = 0; i < n; ++i)
            Pscale += pm::particle_mass(sim.model(), sim.state().particles, i) *
                      std::abs(sim.state().particles.v[d][i]);
        }
        double worst = 0;
        for (int s = 0; s < 1500; ++s) {
          sim.step();
          worst = std::max(worst, std::abs(sim.energy().residual()) / e0);
        }
        for (int d = 0; d < sim.state().particles.dim; ++d)
          EXPECT_LT(std::abs(momentum(sim, d) - P0[d]), 1e-12 * Pscale) << "component " << d;
        EXPECT_EQ(sim.state().broken_bonds, 0u);
        return worst;
      };
      const double regular = run(false), disordered = run(true);
      std::printf("dim %d contacts %d: max |residual| / E0 regular %.3e, disordered %.3e\n",
                  base.specimen.lattice == pm::LatticeKind::Hex2D ? 2 : 3, int(contacts), regular,
                  disordered);
      EXPECT_LT(disordered, 5e-3);
      EXPECT_LT(disordered, 4 * regular + 1e-4) << "the disordered run closes like the regular";
    }
}

// Forces and whole trajectories with s, w and masses do not depend on the thread count.
TEST(BondWeights, BitwiseIdenticalForOneAndTwoThreads) {
  for (const bool contacts : {false, true}) {
    auto run = [contacts](int threads) {
      omp_set_num_threads(threads);
      pm::ModelSpec spec = hex_spec(120 * r0, 50 * r0, 7, 14, pm::BreakRule::PeakForce);
      if (contacts) {
        spec.contacts.mode = pm::ContactMode::Dynamic;
        spec.contacts.law = {0.5 * r0, k};
        spec.contacts.skin = 0.3 * r0;
      }
      pm::BuiltModel b = pm::build_model(spec);
      const std::size_t n = b.state.particles.size();
      EXPECT_GT(n, pm::kMinParallelItems);
      stress_free_disorder(b, 0.05, 41);
      random_mass_scale(b.model, n, 42);
      random_momentum_free_velocities(b.model, b.state, 300.0, 43);
      pm::TimeStepSpec ts;
      ts.safety = 0.2;
      b.model.dt = pm::choose_time_step(b.model, b.state, ts).dt;
      pm::Simulation sim(std::move(b.model), std::move(b.state));
      const std::array<std::vector<double>, 3> f0 = sim.state().particles.f;
      for (int s = 0; s < 600; ++s)
        sim.step();
      return std::make_tuple(f0, sim.state().particles.x, sim.state().broken_bonds);
    };
    const auto a = run(1);
    const auto b = run(2);
    omp_set_num_threads(2);
    EXPECT_GT(std::get<2>(a), 0u) << "the run should break bonds";
    EXPECT_EQ(std::get<2>(a), std::get<2>(b));
    for (int d = 0; d < 2; ++d) {
      const auto &fa = std::get<0>(a)[d], &fb = std::get<0>(b)[d];
      const auto &xa = std::get<1>(a)[d], &xb = std::get<1>(b)[d];
      ASSERT_EQ(xa.size(), xb.size());
      EXPECT_EQ(0, std::memcmp(fa.data(), fb.data(), fa.size() * sizeof(double)));
      EXPECT_EQ(0, std::memcmp(xa.data(), xb.data(), xa.size() * sizeof(double)))
          << "contacts " << contacts;
    }
  }
}

// Unit scales (w = 1, mass_scale = 1) give bitwise the results without the arrays: forces,
// energy, and trajectories through both the fused and the general step.
TEST(BondWeights, UnitScalesAreBitwiseTheRegularLattice) {
  for (const pm::ModelSpec& base : small_models())
    for (const bool contacts : {false, true}) {
      auto run = [&](bool unit) {
        pm::ModelSpec spec = base;
        spec.bond_types[0].rule = pm::BreakRule::PeakForce;
        if (contacts) {
          spec.contacts.mode = pm::ContactMode::Dynamic;
          spec.contacts.law = {0.5 * r0, k};
          spec.contacts.skin = 0.3 * r0;
        }
        pm::BuiltModel b = pm::build_model(spec);
        const std::size_t n = b.state.particles.size();
        if (unit) {
          b.state.slots.stiffness_scale.assign(b.state.slots.neighbour.size(), 1.0);
          b.model.mass_scale.assign(n, 1.0);
        }
        random_velocities(b.state, 200.0, 7);
        pm::TimeStepSpec ts;
        ts.safety = 0.3;
        b.model.dt = pm::choose_time_step(b.model, b.state, ts).dt;
        pm::Simulation sim(std::move(b.model), std::move(b.state));
        for (int s = 0; s < 400; ++s)
          sim.step();
        const pm::EnergyLedger e = sim.energy();
        return std::make_tuple(sim.state().particles.x, sim.state().particles.v, e.kinetic, e.bond,
                               e.broken, sim.model().dt, sim.state().broken_bonds);
      };
      const auto a = run(false), b = run(true);
      EXPECT_GT(std::get<6>(a), 0u) << "the run should break bonds";
      EXPECT_EQ(std::get<2>(a), std::get<2>(b));
      EXPECT_EQ(std::get<3>(a), std::get<3>(b));
      EXPECT_EQ(std::get<4>(a), std::get<4>(b));
      EXPECT_EQ(std::get<5>(a), std::get<5>(b));
      EXPECT_EQ(std::get<6>(a), std::get<6>(b));
      for (int d = 0; d < 3; ++d) {
        const auto &xa = std::get<0>(a)[d], &xb = std::get<0>(b)[d];
        const auto &va = std::get<1>(a)[d], &vb = std::get<1>(b)[d];
        ASSERT_EQ(xa.size(), xb.size());
        if (xa.empty())
          continue; // z in 2-D (memcmp of null pointers is undefined even for 0 bytes)
        EXPECT_EQ(0, std::memcmp(xa.data(), xb.data(), xa.size() * sizeof(double)));
        EXPECT_EQ(0, std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)));
      }
    }
}

// The checkpoint stores both arrays bitwise; a Simulation rebuilt without them (as a restart
// rebuilds the model from the case) and restored continues bitwise as the uninterrupted run.
TEST(BondWeights, CheckpointRestoresScalesAndMassesBitwise) {
  std::filesystem::create_directories(kOut);
  for (const pm::ModelSpec& base : small_models()) {
    pm::ModelSpec spec = base;
    spec.bond_types[0].rule = pm::BreakRule::PeakForce;
    pm::BuiltModel b = pm::build_model(spec);
    const pm::BuiltModel rebuilt = b; // the model as the case gives it: no mass_scale
    const std::size_t n = b.state.particles.size();
    stress_free_disorder(b, 0.08, 51);
    random_mass_scale(b.model, n, 52);
    random_momentum_free_velocities(b.model, b.state, 200.0, 53);
    pm::TimeStepSpec ts;
    ts.safety = 0.3;
    b.model.dt = pm::choose_time_step(b.model, b.state, ts).dt;
    pm::Model fresh = rebuilt.model;
    fresh.dt = b.model.dt;
    pm::Simulation sim(std::move(b.model), std::move(b.state));
    for (int s = 0; s < 200; ++s)
      sim.step();
    pm::CheckpointData c;
    c.case_toml = "# test";
    c.simulation = sim.snapshot();
    const std::string path = kOut + "/weights.checkpoint.h5";
    pm::write_checkpoint(path, c);
    pm::CheckpointData r = pm::read_checkpoint(path);
    const pm::BondSlots &s0 = sim.state().slots, &s1 = r.simulation.state.slots;
    EXPECT_EQ(s1.rest_scale, s0.rest_scale);
    EXPECT_EQ(s1.stiffness_scale, s0.stiffness_scale);
    EXPECT_EQ(r.simulation.mass_scale, sim.model().mass_scale);
    EXPECT_EQ(s1.stiffness_scale.size(), s0.storage_size(n));
    EXPECT_EQ(r.simulation.mass_scale.size(), n);

    pm::Simulation again(std::move(fresh), rebuilt.state);
    EXPECT_TRUE(again.model().mass_scale.empty());
    again.restore(std::move(r.simulation));
    EXPECT_EQ(again.model().mass_scale, sim.model().mass_scale);
    for (int s = 0; s < 300; ++s) {
      sim.step();
      again.step();
    }
    EXPECT_GT(sim.state().broken_bonds, 0u) << "the run should break bonds";
    EXPECT_EQ(again.state().broken_bonds, sim.state().broken_bonds);
    EXPECT_EQ(again.energy().residual(), sim.energy().residual());
    for (int d = 0; d < sim.state().particles.dim; ++d) {
      EXPECT_EQ(again.state().particles.x[d], sim.state().particles.x[d]);
      EXPECT_EQ(again.state().particles.v[d], sim.state().particles.v[d]);
    }
    // A mass_scale of the wrong length is refused.
    pm::SimulationSnapshot bad = sim.snapshot();
    bad.mass_scale.pop_back();
    EXPECT_THROW(again.restore(bad), pm::ModelError);
    // So is one whose particles are numbered differently (bond counts at t = 0 differ).
    pm::SimulationSnapshot shuffled = sim.snapshot();
    std::vector<std::uint8_t>& ic = shuffled.state.slots.initial_count;
    const auto other = std::find_if(ic.begin(), ic.end(), [&](auto v) { return v != ic[0]; });
    ASSERT_NE(other, ic.end());
    std::swap(ic[0], *other);
    EXPECT_THROW(again.restore(shuffled), pm::ModelError);
  }
}

// The run file carries the per-particle masses, and `pmfrag fragments` uses them.
TEST(BondWeights, RunFileCarriesParticleMasses) {
  std::filesystem::create_directories(kOut);
  pm::BuiltModel b = pm::build_model(hex_spec(14 * r0, 12 * r0));
  const std::size_t n = b.state.particles.size();
  random_mass_scale(b.model, n, 61);
  pm::TimeStepSpec ts;
  b.model.dt = pm::choose_time_step(b.model, b.state, ts).dt;
  pm::Simulation sim(std::move(b.model), std::move(b.state));
  const std::string path = kOut + "/masses.h5";
  {
    pm::RunMetadata meta;
    meta.case_toml = "# test";
    meta.series_columns = {"time"};
    meta.overwrite = true; // a rerun of the test replaces its own file
    pm::RunWriter w(path, sim, meta);
    w.write_frame(sim);
    w.close();
  }
  pm::verify_run_file(path);
  const pm::RunReader reader(path);
  const pm::LatticeRecord lat = reader.lattice();
  EXPECT_EQ(lat.mass_scale, sim.model().mass_scale);
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(lat.particle_mass(i), pm::particle_mass(sim.model(), sim.state().particles, i));
    total += lat.particle_mass(i);
  }
  const pm::RunFragments f = pm::fragments_of_run(reader, std::nullopt, {});
  EXPECT_NEAR(f.specimen_mass, total, 1e-12 * total);
  EXPECT_GT(std::abs(total - double(n) * sim.model().motion[0].mass), 1e-3 * total)
      << "the masses differ from the class mass";
}

} // namespace
