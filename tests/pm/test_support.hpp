// Small model factories shared by the engine tests.
#pragma once

#include <random>

#include "pm/model_builder.hpp"
#include "pm/shapes.hpp"
#include "pm/simulation.hpp"
#include "pm/stable_time_step.hpp"
#include "pm/time_step.hpp"

namespace pmtest {

constexpr double r0 = 0.002;     // [m]
constexpr double k = 8.660254e7; // [N/m]
constexpr double rho = 2700;     // [kg/m^3]

inline pm::ModelSpec hex_spec(double w, double h, int p = 7, int q = 14,
                              pm::BreakRule rule = pm::BreakRule::Never) {
  pm::ModelSpec s;
  s.specimen.lattice = pm::LatticeKind::Hex2D;
  s.specimen.r0 = r0;
  s.specimen.thickness = r0;
  s.specimen.shape = pm::make_box(2, {0, 0, 0}, {w, h, 0});
  s.specimen.base_phase = "rock";
  s.phases = {{"rock", rho}};
  pm::BondTypeSpec b;
  b.name = "rock-rock";
  b.phase_a = b.phase_b = "rock";
  b.nearest.p = p;
  b.nearest.q = q;
  b.nearest.k = k;
  b.rule = rule;
  s.bond_types = {b};
  return s;
}

inline pm::ModelSpec bcc_spec(double edge) {
  pm::ModelSpec s;
  s.specimen.lattice = pm::LatticeKind::Bcc3D;
  s.specimen.r0 = r0;
  s.specimen.shape = pm::make_box(3, {0, 0, 0}, {edge, edge, edge});
  s.specimen.base_phase = "rock";
  s.phases = {{"rock", rho}};
  pm::BondTypeSpec b;
  b.name = "rock-rock";
  b.phase_a = b.phase_b = "rock";
  b.nearest.k = k;
  b.next = pm::ShellLawSpec{7, 14, 0.5 * k, std::nullopt};
  b.rule = pm::BreakRule::Never;
  s.bond_types = {b};
  return s;
}

// dt = safety * Gershgorin bound.
inline pm::Simulation make_sim(const pm::ModelSpec& spec, double safety = 0.3,
                               double compression = 0.0, void (*init)(pm::State&) = nullptr) {
  pm::BuiltModel b = pm::build_model(spec);
  pm::TimeStepSpec ts; // the engine's one dt rule (pm/time_step.hpp)
  ts.safety = safety;
  ts.max_compression = compression;
  b.model.dt = pm::choose_time_step(b.model, b.state, ts).dt;
  if (init)
    init(b.state);
  return pm::Simulation(std::move(b.model), std::move(b.state));
}

inline void random_velocities(pm::State& s, double v_rms, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, v_rms);
  auto& p = s.particles;
  for (int d = 0; d < p.dim; ++d) {
    double mean = 0;
    for (auto& v : p.v[d]) {
      v = g(rng);
      mean += v;
    }
    mean /= double(p.size());
    for (auto& v : p.v[d])
      v -= mean; // zero net momentum (equal masses)
  }
}

// A rock specimen w x h with a steel platen covering it from y = platen_bottom up, in one
// lattice, the two phases a contact-only pair (no bond joins them), the platen a group
// "platen" and the bottom row a fixed group "base". Contacts and loading are the caller's.
inline pm::ModelSpec platen_on_base(double w, double h, double platen_bottom) {
  pm::ModelSpec s = hex_spec(w, h);
  s.phases.push_back({"steel", 7800});
  const pm::RegionPtr platen = pm::make_box(2, {-r0, platen_bottom, 0}, {w + r0, h + r0, 0});
  s.specimen.inclusions = {{platen, "steel"}};
  pm::BondTypeSpec steel = s.bond_types[0];
  steel.name = "steel-steel";
  steel.phase_a = steel.phase_b = "steel";
  s.bond_types.push_back(steel);
  s.contact_only_pairs = {{"steel", "rock"}};
  s.groups = {{"platen", platen},
              {"base", pm::make_box(2, {-r0, -0.1 * r0, 0}, {w + r0, 0.1 * r0, 0})}};
  pm::ConstraintSpec fixed; // the rock stands on a rigid base
  fixed.name = fixed.group = "base";
  fixed.mask = 3;
  s.constraints = {fixed};
  return s;
}

} // namespace pmtest
