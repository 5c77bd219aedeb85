// The model (fixed after set-up) and the state it evolves: the data a Simulation advances,
// a checkpoint stores and the output layers read.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bond_classes.hpp"
#include "bond_slots.hpp"
#include "boundary.hpp"
#include "contacts.hpp"
#include "particles.hpp"

namespace pm {

// Everything a run needs besides the evolving state; fixed after set-up.
struct Model {
  double r0 = 0;        // lattice spacing [m]
  double thickness = 0; // plate thickness (2-D) [m]; 0 in 3-D
  std::vector<std::string> phase_names;
  BondClassTable classes;
  std::vector<MotionClass> motion;
  // Per-particle mass factor: m_i = motion[motion_i].mass * mass_scale[i] (disordered
  // networks, whose particles' masses come from their Voronoi cells); empty: every particle
  // has its motion class's mass. The classes keep their roles (phase, prescribed components).
  // Read masses through particle_mass() below.
  std::vector<double> mass_scale;
  std::vector<Group> groups;
  std::vector<VelocityConstraint> constraints;
  std::vector<GroupForce> group_forces;
  ContactSettings contacts;
  // Local non-viscous damping coefficient alpha in [0, 1) ([damping] local; 0 = off):
  // f_i <- f_i - alpha |f_i| sign(v_i) per particle and component (doc/model.md).
  double local_damping = 0;
  double dt = 0; // [s]
};

// The mass of particle i [kg].
inline double particle_mass(const Model& m, const Particles& p, std::size_t i) {
  const double mc = m.motion[p.motion[i]].mass;
  return m.mass_scale.empty() ? mc : mc * m.mass_scale[i];
}

// The evolving state: everything a checkpoint must hold.
struct State {
  Particles particles;
  BondSlots slots;
  double time = 0; // [s]
  std::uint64_t step = 0;
  double broken_energy = 0;   // bond energy carried off by broken bonds [J]
  double boundary_work = 0;   // work done by prescribed motion [J]
  double damped_energy = 0;   // energy taken out by local damping [J] (>= 0 on the whole)
  double friction_energy = 0; // dissipated by contact friction slips [J] (>= 0 on the whole)
  std::uint64_t broken_bonds = 0;
};

struct EnergyLedger {
  double kinetic = 0, bond = 0, contact = 0, broken = 0, work = 0;
  double damped = 0;   // dissipated by local damping (0 when off)
  double friction = 0; // dissipated by contact friction (0 when off); contact holds the
                       // shear springs' k_t |xi|^2 / 2
  double initial = 0;  // kinetic + bond + contact at t = 0
  // kinetic + bond + contact + broken + damped + friction - work - initial: zero up to
  // integration error.
  double residual() const {
    return kinetic + bond + contact + broken + damped + friction - work - initial;
  }
};

} // namespace pm
