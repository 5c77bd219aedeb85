// Coulomb friction on contacts ([contacts] friction, tangential_ratio): a particle sliding on
// a fixed one under a normal load decelerates at mu N / m and stops, dissipating mu N times
// the slip distance; below the slip limit the shear spring holds a tangential load at F / k_t
// without dissipation; the ledger closes with friction and damping; the history survives list
// rebuilds, checkpoints and thread counts bitwise; the case keys are range-checked.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <omp.h>
#include <sstream>

#include "case_error_support.hpp"
#include "pm/bond_forces.hpp" // kMinParallelItems
#include "pm/case/case_file.hpp"
#include "pm/errors.hpp"
#include "pm/output/checkpoint_file.hpp"
#include "test_support.hpp"

namespace {

using namespace pmtest;

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// ---- a slider pressed onto a fixed particle ------------------------------------------------

// Two particles that touch without a bond (phases "steel" and "rock", a contact-only pair): a
// fixed "plate" particle and a "slider" pressed onto it by the load N along -n, n the unit
// vector from plate to slider. The activation distance r_a = r0 (1 + eps) puts the contact at
// rest with F_n = k_c eps r0 = N, so the normal direction starts in equilibrium.
//   2-D: the two sites of a hex row, n = x, sliding along t = y;
//   3-D: a BCC corner and the body centre, n = (1, 1, 1) / sqrt 3, t = (1, -1, 0) / sqrt 2
//        (a tangent plane oblique to every axis).
struct Slider {
  pm::ModelSpec spec;
  pm::Vec3 n{}, t{};
  double N = 0; // normal load [N]
};

constexpr double kEps = 1e-5; // r_a / r0 - 1: overlap at rest [r0]

Slider pressed_pair(int dim, double mu, double skin) {
  Slider s;
  const double a = 2.0 * r0 / std::sqrt(3.0); // BCC cube edge
  if (dim == 2) {
    s.spec = hex_spec(1.0 * r0, 0.1 * r0); // sites (0, 0) and (r0, 0)
    s.n = {1, 0, 0};
    s.t = {0, 1, 0};
  } else {
    s.spec = bcc_spec(0.51 * a); // the corner (0, 0, 0) and the centre a (1, 1, 1) / 2
    const double c = 1 / std::sqrt(3.0), h = 1 / std::sqrt(2.0);
    s.n = {c, c, c};
    s.t = {h, -h, 0};
  }
  pm::ModelSpec& m = s.spec;
  const double lo = dim == 2 ? 0.5 * r0 : 0.3 * a; // the slider's box starts here
  const auto box = [&](double from, double to) {
    return dim == 2 ? pm::make_box(2, {from, -r0, 0}, {to, r0, 0})
                    : pm::make_box(3, {from, from, from}, {to, to, to});
  };
  m.phases.push_back({"steel", rho});
  m.specimen.inclusions = {{box(lo, 2 * r0), "steel"}};
  m.contact_only_pairs = {{"steel", "rock"}};
  m.groups = {{"slider", box(lo, 2 * r0)}, {"plate", box(-r0, lo)}};
  pm::ConstraintSpec fixed;
  fixed.name = fixed.group = "plate";
  fixed.mask = dim == 2 ? 3 : 7;
  m.constraints = {fixed};
  s.N = k * kEps * r0;
  pm::ForceLoadSpec load;
  load.name = "press";
  load.group = "slider";
  load.mask = fixed.mask;
  for (int d = 0; d < dim; ++d)
    load.force[d] = pm::TimeFunction::constant(-s.N * s.n[d]);
  m.force_loads = {load};
  m.contacts.mode = pm::ContactMode::Dynamic;
  m.contacts.law.activation = (1 + kEps) * r0;
  m.contacts.law.stiffness = k;
  m.contacts.skin = skin;
  m.contacts.friction = mu;
  return s;
}

struct SliderState {
  double along = 0; // displacement of the slider along t [m]
  double speed = 0; // velocity along t [m/s]
};

// The slider is the particle in group "slider".
SliderState slider_state(const pm::Simulation& sim, const pm::Vec3& t, const pm::Vec3& x0) {
  const std::uint32_t i = sim.model().groups[0].particles.at(0);
  const auto& p = sim.state().particles;
  SliderState s;
  for (int d = 0; d < p.dim; ++d) {
    s.along += (p.x[d][i] - x0[d]) * t[d];
    s.speed += p.v[d][i] * t[d];
  }
  return s;
}

pm::Vec3 slider_position(const pm::Simulation& sim) {
  const std::uint32_t i = sim.model().groups[0].particles.at(0);
  const auto& p = sim.state().particles;
  pm::Vec3 x{0, 0, 0};
  for (int d = 0; d < p.dim; ++d)
    x[d] = p.x[d][i];
  return x;
}

void give_slider_velocity(Slider& s, double v0) {
  s.spec.initial_velocities = {
      {"slider",
       std::uint8_t(s.spec.specimen.lattice == pm::LatticeKind::Hex2D ? 3 : 7),
       {v0 * s.t[0], v0 * s.t[1], v0 * s.t[2]}}};
}

// Slides the slider from speed v0 until it stops and some stick periods beyond; asserts the
// analytic deceleration, stopping time and distance, and the dissipation.
void slide_and_stop(int dim) {
  const double mu = 0.5;
  Slider s = pressed_pair(dim, mu, 0.3 * r0);
  {
    pm::Simulation probe = make_sim(s.spec);
    ASSERT_EQ(probe.state().particles.size(), 2u);
    ASSERT_EQ(probe.model().groups[0].particles.size(), 1u);
  }
  // Slide 2e-3 r0: the pair's normal turns by 2e-3 rad, so the normal load's tangential part
  // (N theta) stays below 0.4 % of mu N, and the pre-slip spring travel mu N / k_t = mu eps r0
  // is 0.25 % of the slide.
  const pm::BuiltModel b = pm::build_model(s.spec);
  const double m = b.model.motion[b.state.particles.motion[b.model.groups[0].particles[0]]].mass;
  const double decel = mu * s.N / m; // [m/s^2]
  const double slide = 2e-3 * r0;
  const double v0 = std::sqrt(2 * decel * slide);
  give_slider_velocity(s, v0);
  pm::Simulation sim = make_sim(s.spec, 0.03); // ~600 steps to the stop
  const double kt = sim.contacts().tangential_stiffness();
  EXPECT_EQ(kt, k); // tangential_ratio defaults to 1
  const pm::Vec3 x0 = slider_position(sim);
  const double dt = sim.model().dt, e_kin0 = 0.5 * m * v0 * v0;
  // The pair turns by theta = s / r0 as the slider moves s along t: the contact force has
  // F_n (sin theta - mu cos theta) along t, and the normal balance -N + F_n (cos theta +
  // mu sin theta) = 0 gives F_n = N (1 - mu theta), so s'' = -a + w^2 s to first order,
  // w^2 = (1 + mu^2) N / (m r0): v(t) = v0 cosh wt - (a / w) sinh wt stops at
  // tanh w t = w v0 / a, after s = (a / w^2)(1 - cosh wt) + (v0 / w) sinh wt.
  const double w = std::sqrt((1 + mu * mu) * s.N / (m * r0));
  const double t_stop = std::atanh(w * v0 / decel) / w;
  const double s_pred =
      decel / (w * w) * (1 - std::cosh(w * t_stop)) + v0 / w * std::sinh(w * t_stop);
  const auto v_pred = [&](double t) {
    return v0 * std::cosh(w * t) - decel / w * std::sinh(w * t);
  };
  // Deceleration from the speeds at 20 % and 80 % of the stopping time; the stop
  // interpolated between the last two steps.
  double t1 = -1, v1 = 0, t2 = -1, v2 = 0, v_prev = v0, worst = 0;
  while (slider_state(sim, s.t, x0).speed > 0) {
    v_prev = slider_state(sim, s.t, x0).speed;
    sim.step();
    const double t = sim.state().time, v = slider_state(sim, s.t, x0).speed;
    if (t1 < 0 && t >= 0.2 * t_stop)
      t1 = t, v1 = v;
    if (t2 < 0 && t >= 0.8 * t_stop)
      t2 = t, v2 = v;
    worst = std::max(worst, std::abs(sim.energy().residual()));
    ASSERT_LT(t, 2 * t_stop) << "the slider does not stop";
  }
  const SliderState at_stop = slider_state(sim, s.t, x0);
  const double stopped_at = sim.state().time - dt * (-at_stop.speed) / (v_prev - at_stop.speed);
  const double s_stop = at_stop.along;
  const pm::EnergyLedger e_stop = sim.energy();
  const double measured = (v1 - v2) / (t2 - t1);
  // What slipped is the slide less the spring's travel mu N / k_t (it points back, loaded at
  // the limit), under F_n = N (1 - mu s / r0): D = mu N (s_slip - mu s_slip^2 / (2 r0)).
  const double slip = s_stop - mu * s.N / kt;
  const double d_pred = mu * s.N * (slip - mu * slip * slip / (2 * r0));
  std::printf("%d-D slide: deceleration %.6g (mu N / m %.6g, with the turn %.6g), stop at %.6g s "
              "(%.6g), distance %.6g m (%.6g), friction %.6g J (%.6g; mu N s_slip %.6g), "
              "residual %.3g J of %.3g J\n",
              dim, measured, decel, (v_pred(t1) - v_pred(t2)) / (t2 - t1), stopped_at, t_stop,
              s_stop, s_pred, e_stop.friction, d_pred, mu * s.N * slip, worst, e_kin0);
  EXPECT_NEAR(measured / decel, 1.0, 5e-3); // the turn's share, below 2 theta / mu = 0.8 %
  EXPECT_NEAR(measured / ((v_pred(t1) - v_pred(t2)) / (t2 - t1)), 1.0, 5e-4);
  // The friction force starts from 0 (xi = 0 at t = 0; the first half-kick has none) and
  // reaches mu N after the spring's travel mu N / k_t: an onset delay below
  // tau = dt / 2 + mu N / (k_t v0), so the speed stays within a tau of the prediction.
  const double tau = 0.5 * dt + mu * s.N / (kt * v0);
  EXPECT_LT(std::abs(v1 - v_pred(t1)), decel * tau);
  EXPECT_LT(std::abs(v2 - v_pred(t2)), decel * tau);
  EXPECT_LT(std::abs(stopped_at - t_stop), tau);
  EXPECT_LT(std::abs(s_stop - s_pred), v0 * tau);
  EXPECT_NEAR(e_stop.friction / d_pred, 1.0, 1e-3);
  EXPECT_NEAR(e_stop.friction / (mu * s.N * slip), 1.0, 2e-3);
  // kinetic + contact (with k_t |xi|^2 / 2) + friction - work = initial, up to velocity
  // Verlet's own offset: the kinetic energy it books differs from the trapezoid work by
  // dt^2 (|f(0)|^2 - |f(t)|^2) / (8 m), here with |f| <= mu N.
  const double verlet = dt * dt * mu * s.N * mu * s.N / (8 * m);
  EXPECT_LT(worst, 1.05 * verlet) << "Verlet's offset " << verlet;

  // Stopped: it oscillates in the stick spring, amplitude mu N / k_t about xi = 0 and speed at
  // most omega times that, omega = sqrt(k_t / m), and dissipates nothing more.
  const double period = 2 * M_PI * std::sqrt(m / kt);
  double v_max = 0, lo = s_stop, hi = s_stop;
  while (sim.state().time < stopped_at + 5 * period) {
    sim.step();
    const SliderState st = slider_state(sim, s.t, x0);
    v_max = std::max(v_max, std::abs(st.speed));
    lo = std::min(lo, st.along);
    hi = std::max(hi, st.along);
    worst = std::max(worst, std::abs(sim.energy().residual()));
  }
  const double amplitude = mu * s.N / kt;
  EXPECT_LT(v_max, 1.02 * amplitude * std::sqrt(kt / m)) << "v0 " << v0;
  EXPECT_LT(hi - s_stop, 0.02 * amplitude);
  EXPECT_GT(lo - s_stop, -2.02 * amplitude);
  EXPECT_LT(sim.energy().friction - e_stop.friction, 1e-3 * e_stop.friction);
  EXPECT_LT(worst, 1.05 * verlet);
}

TEST(Friction, SliderDeceleratesAtMuNOverMAndStops2D) {
  slide_and_stop(2);
}

TEST(Friction, SliderDeceleratesAtMuNOverMAndStops3D) {
  slide_and_stop(3);
}

// A tangential load F = 0.3 mu N on a pressed slider, from rest: the shear spring holds it.
// Undamped the slider swings between 0 and 2 F / k_t about F / k_t; settled by local damping it
// rests at F / k_t. Nothing slips (friction stays exactly 0) and kinetic + contact + damped -
// work = initial.
TEST(Friction, BelowTheSlipLimitTheSpringHoldsTheLoadWithoutDissipation) {
  for (int dim : {2, 3})
    for (double alpha : {0.0, 0.5}) {
      const double mu = 0.5;
      Slider s = pressed_pair(dim, mu, 0.3 * r0);
      const double F = 0.3 * mu * s.N; // the undamped swing peaks at 2 F < mu N
      for (int d = 0; d < dim; ++d)
        s.spec.force_loads[0].force[d] = pm::TimeFunction::constant(-s.N * s.n[d] + F * s.t[d]);
      s.spec.local_damping = alpha;
      pm::Simulation sim = make_sim(s.spec, 0.1);
      const pm::Vec3 x0 = slider_position(sim);
      const double kt = sim.contacts().tangential_stiffness(), u = F / kt;
      double worst = 0, lo = 0, hi = 0;
      for (int step = 0; step < 3000; ++step) {
        sim.step();
        worst = std::max(worst, std::abs(sim.energy().residual()));
        lo = std::min(lo, slider_state(sim, s.t, x0).along);
        hi = std::max(hi, slider_state(sim, s.t, x0).along);
      }
      const SliderState st = slider_state(sim, s.t, x0);
      const pm::EnergyLedger e = sim.energy();
      std::printf("%d-D stick, alpha %.1f: displacement %.6g m, swing [%.6g, %.6g] m (F / k_t "
                  "%.6g), friction %g J, damped %.4g J, work %.4g J, residual %.3g J\n",
                  dim, alpha, st.along, lo, hi, u, e.friction, e.damped, e.work, worst);
      EXPECT_EQ(e.friction, 0.0) << dim;
      // The normal load turns with the pair by theta = u / r0 and pushes the slider on with
      // N theta: the stiffness seen is k_t - N / r0 = k_t (1 - 1e-5).
      if (alpha == 0) {
        EXPECT_NEAR(0.5 * (lo + hi) / u, 1.0, 1e-4) << dim;
        EXPECT_NEAR(hi / (2 * u), 1.0, 1e-3) << dim;
      } else {
        EXPECT_NEAR(st.along / u, 1.0, 1e-4) << dim;
        // The work F u of the load went half into the spring (F^2 / (2 k_t), in contact),
        // half into damping.
        EXPECT_NEAR(e.damped / (0.5 * F * u), 1.0, 1e-2) << dim;
      }
      // The ledger closes up to velocity Verlet's offset dt^2 |f|^2 / (8 m), the net force
      // |f| <= (1 + alpha) F (the load, the spring's pull back, and local damping on top).
      const double m = sim.model().motion[sim.state().particles.motion[0]].mass;
      const double dt = sim.model().dt, f = (1 + alpha) * F;
      EXPECT_LT(worst, 1.05 * dt * dt * f * f / (8 * m)) << dim;
    }
}

// Bitwise the same slide with a skin so thin that the list is rebuilt every few steps: the
// history is carried over every rebuild (dropping it would restart the spring at 0).
TEST(Friction, HistorySurvivesVerletListRebuilds) {
  auto run = [](double skin) {
    Slider s = pressed_pair(2, 0.5, skin);
    give_slider_velocity(s, 0.4);
    pm::Simulation sim = make_sim(s.spec, 0.03);
    for (int step = 0; step < 600; ++step)
      sim.step();
    return std::make_tuple(sim.state().particles.x, sim.energy().friction,
                           sim.contacts().rebuilds());
  };
  const auto [x_thick, f_thick, rebuilds_thick] = run(0.3 * r0);
  const auto [x_thin, f_thin, rebuilds_thin] = run(5e-5 * r0);
  std::printf("rebuilds: skin 0.3 r0 %zu, skin 5e-5 r0 %zu\n", rebuilds_thick, rebuilds_thin);
  EXPECT_GT(rebuilds_thin, rebuilds_thick + 10);
  EXPECT_GT(f_thick, 0.0);
  EXPECT_EQ(f_thin, f_thick);
  EXPECT_TRUE(same_bits(x_thin[0], x_thick[0]) && same_bits(x_thin[1], x_thick[1]));
}

// ---- a platen sliding over a specimen --------------------------------------------------------

// A steel platen, a contact-only pair with the rock below it, dropped obliquely onto the rock,
// which stands on a fixed base: friction acts between the phases, local damping everywhere.
// 60 x 24 r0 (~1700 particles, ~5000 listed pairs: the contact loop is split between threads).
pm::ModelSpec oblique_platen(double mu, double alpha) {
  pm::ModelSpec s = platen_on_base(60 * r0, 24 * r0, 18.5 * r0);
  s.initial_velocities = {{"platen", 3, {30.0, -20.0, 0}}};
  s.contacts.mode = pm::ContactMode::Dynamic;
  s.contacts.law.activation = 0.9 * r0; // the listed pairs (within 1.2 r0) include the lattice's
  s.contacts.law.stiffness = k;
  s.contacts.skin = 0.3 * r0;
  s.contacts.friction = mu;
  s.local_damping = alpha;
  return s;
}

constexpr int kPlatenSteps = 1500;

TEST(Friction, PlatenLedgerClosesWithFrictionAndDamping) {
  pm::Simulation sim = make_sim(oblique_platen(0.5, 0.05), 0.3);
  ASSERT_GE(sim.contacts().listed_pairs(), pm::kMinParallelItems);
  double worst = 0;
  std::size_t most_active = 0, most_loaded = 0;
  const auto& p = sim.state().particles;
  const auto& list = sim.contacts().list();
  for (int step = 0; step < kPlatenSteps; ++step) {
    sim.step();
    worst = std::max(worst, std::abs(sim.energy().residual()));
    most_active = std::max(most_active, sim.contacts().active_pairs());
    // Only steel-rock pairs touch (bonds never break), so only they carry history.
    std::size_t loaded = 0;
    for (std::size_t q = 0; q < list.size(); ++q)
      if (sim.contacts().shear(0)[q] != 0.0 || sim.contacts().shear(1)[q] != 0.0) {
        ++loaded;
        ASSERT_NE(p.phase[list.pair_i()[q]], p.phase[list.pair_j()[q]]) << q;
      }
    ASSERT_LE(loaded, sim.contacts().active_pairs());
    most_loaded = std::max(most_loaded, loaded);
  }
  const pm::EnergyLedger e = sim.energy();
  std::printf(
      "platen: initial %.4g J, friction %.4g J, damped %.4g J, contact %.4g J, work %.4g J, "
      "worst residual %.3g J, most active contacts %zu, most with history %zu\n",
      e.initial, e.friction, e.damped, e.contact, e.work, worst, most_active, most_loaded);
  EXPECT_GT(most_active, 20u);
  EXPECT_GT(e.friction, 1e-3 * e.initial);
  EXPECT_GT(e.damped, 1e-3 * e.initial);
  EXPECT_LT(worst, 1e-3 * e.initial);
  EXPECT_GT(most_loaded, 20u);
}

TEST(Friction, BitwiseIdenticalForOneAndTwoThreads) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    pm::Simulation sim = make_sim(oblique_platen(0.5, 0.05), 0.3);
    for (int step = 0; step < kPlatenSteps / 2; ++step)
      sim.step();
    return std::make_tuple(sim.state().particles.x, sim.energy().friction, sim.contacts().shear(0),
                           sim.contacts().shear(1));
  };
  const auto a = run(1), b = run(2);
  omp_set_num_threads(2);
  EXPECT_TRUE(same_bits(std::get<0>(a)[0], std::get<0>(b)[0]) &&
              same_bits(std::get<0>(a)[1], std::get<0>(b)[1]));
  EXPECT_GT(std::get<1>(a), 0.0);
  EXPECT_EQ(std::get<1>(a), std::get<1>(b));
  EXPECT_TRUE(same_bits(std::get<2>(a), std::get<2>(b)) &&
              same_bits(std::get<3>(a), std::get<3>(b)));
}

// Snapshot -> checkpoint file -> new Simulation: continues bitwise as the uninterrupted run.
TEST(Friction, CheckpointRestartIsBitwise) {
  const pm::ModelSpec spec = oblique_platen(0.5, 0.05);
  pm::Simulation a = make_sim(spec, 0.3);
  for (int step = 0; step < kPlatenSteps / 2; ++step)
    a.step();
  ASSERT_GT(a.energy().friction, 0.0);
  pm::CheckpointData cd;
  cd.case_toml = "# test";
  cd.simulation = a.snapshot();
  const auto dir = std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "friction";
  std::filesystem::create_directories(dir);
  const std::string ck = (dir / "platen.checkpoint.h5").string();
  pm::write_checkpoint(ck, cd);
  pm::Simulation b = make_sim(spec, 0.3);
  b.restore(pm::read_checkpoint(ck).simulation);
  for (int step = 0; step < kPlatenSteps / 2; ++step) {
    a.step();
    b.step();
  }
  for (int d = 0; d < 2; ++d) {
    EXPECT_TRUE(same_bits(a.state().particles.x[d], b.state().particles.x[d]));
    EXPECT_TRUE(same_bits(a.state().particles.v[d], b.state().particles.v[d]));
    EXPECT_TRUE(same_bits(a.contacts().shear(d), b.contacts().shear(d)));
  }
  const pm::EnergyLedger ea = a.energy(), eb = b.energy();
  EXPECT_EQ(ea.friction, eb.friction);
  EXPECT_EQ(ea.residual(), eb.residual());
  // A frictionless snapshot cannot continue a case with friction (it has no history).
  pm::Simulation frictionless = make_sim(oblique_platen(0.0, 0.05), 0.3);
  pm::Simulation c = make_sim(spec, 0.3);
  frictionless.step();
  EXPECT_THROW(c.restore(frictionless.snapshot()), pm::ModelError);
  EXPECT_EQ(c.state().step, 0u) << "a refused checkpoint leaves the simulation as it was";
}

// mu = 0 is the frictionless code path: no history is kept and the step is today's (the
// contact forces, energies and ledger are those of the frictionless law; cases without the
// key are unchanged bitwise, see the report of this change for the run comparison).
TEST(Friction, ZeroFrictionKeepsNoHistoryAndDiffersFromFriction) {
  pm::Simulation none = make_sim(oblique_platen(0.0, 0.0), 0.3);
  pm::Simulation some = make_sim(oblique_platen(0.5, 0.0), 0.3);
  EXPECT_FALSE(none.contacts().friction());
  EXPECT_EQ(none.contacts().tangential_stiffness(), 0.0);
  EXPECT_EQ(none.force_sources(), some.force_sources());
  for (int step = 0; step < 300; ++step) {
    none.step();
    some.step();
  }
  for (int d = 0; d < 3; ++d) {
    EXPECT_TRUE(none.contacts().shear(d).empty());
    EXPECT_TRUE(none.snapshot().contacts.shear[d].empty());
  }
  EXPECT_EQ(none.energy().friction, 0.0);
  EXPECT_GT(some.energy().friction, 0.0);
  EXPECT_FALSE(same_bits(none.state().particles.x[0], some.state().particles.x[0]));
}

// ---- case keys -----------------------------------------------------------------------------

const std::string kSmall = std::string(PMFRAG_TEST_DATA_DIR) + "/cases/small_pull.toml";

std::string with_contacts(const std::string& keys) {
  std::ifstream in(kSmall);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  const auto at = text.find("[output]");
  EXPECT_NE(at, std::string::npos);
  text.insert(at, "[contacts]\nmode = \"dynamic\"\n" + keys + "\n");
  return text;
}

TEST(CaseFriction, ReadDefaultedAndRangeChecked) {
  const pm::CaseFile on = pm::read_case_text(with_contacts("friction = 0.4"), "x.toml");
  EXPECT_EQ(on.model.contacts.friction, 0.4);
  EXPECT_EQ(on.model.contacts.tangential_ratio, 1.0);
  EXPECT_NE(on.resolved_toml.find("tangential_ratio = 1"), std::string::npos);
  const pm::CaseFile ratio =
      pm::read_case_text(with_contacts("friction = 0.4\ntangential_ratio = 0.2857"), "x.toml");
  EXPECT_EQ(ratio.model.contacts.tangential_ratio, 0.2857);
  // Absent: frictionless, and nothing written back into the resolved case.
  const pm::CaseFile off = pm::read_case_text(with_contacts(""), "x.toml");
  EXPECT_EQ(off.model.contacts.friction, 0.0);
  EXPECT_EQ(off.resolved_toml.find("friction"), std::string::npos);
  EXPECT_EQ(off.resolved_toml.find("tangential_ratio"), std::string::npos);
  expect_case_error(with_contacts("friction = -0.5"), "friction");
  expect_case_error(with_contacts("friction = 0.5\ntangential_ratio = -1.0"), "tangential_ratio");
  expect_case_error(with_contacts("friction = 0.5\ntangential_ratio = 0.0"), "tangential_ratio");
  expect_case_error(with_contacts("friction = 0.5\ntangential_ratio = 1.5"), "tangential_ratio");
  expect_case_error(with_contacts("tangential_ratio = 0.5"), "tangential_ratio");
}

TEST(CaseFriction, BuiltModelsRefuseBadValues) {
  Slider s = pressed_pair(2, -0.1, 0.3 * r0);
  EXPECT_THROW(make_sim(s.spec), std::invalid_argument);
  s = pressed_pair(2, 0.5, 0.3 * r0);
  s.spec.contacts.tangential_ratio = -1;
  EXPECT_THROW(make_sim(s.spec), std::invalid_argument);
}

} // namespace
