// The time integrator and the state it advances: velocity Verlet over bonds and contacts,
// with prescribed-velocity constraints, bond breaking, and the energy ledger.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "contacts.hpp"
#include "fracture.hpp"
#include "model.hpp"

namespace pm {

// Everything a Simulation holds between steps besides its (rebuildable) Model: a restart
// from it continues bitwise as the uninterrupted run would.
struct SimulationSnapshot {
  State state;
  double initial_energy = 0;                    // [J]
  std::vector<double> constrained_force_before; // [N], prescribed components
  std::vector<std::uint8_t> over_break;
  ContactsState contacts;
  // The local-damping force of the last evaluation, component-major (dim x n) [N]; empty
  // when damping is off.
  std::vector<double> damping_force;
  // Model::mass_scale the run used (empty: class masses); restore() puts it back.
  std::vector<double> mass_scale;
};

// The contributions to the interparticle force f, in the order they are added. The fused
// bond-force-and-kick kernel is used only when the list is exactly {Bonds}, so a new source
// added here can never be skipped by it.
// LocalDamping is last: it acts on the sum of the others.
enum class ForceSource { Bonds, Contacts, GroupForces, LocalDamping };

class Simulation {
public:
  Simulation(Model model, State state);

  // One velocity-Verlet step of size dt; reads like the algorithm.
  void step();

  const Model& model() const { return model_; }
  const State& state() const { return state_; }
  State& mutable_state() { return state_; }
  const Contacts& contacts() const { return contacts_; }

  // Break events since the last call (the runner writes and clears them).
  std::vector<BreakEvent> take_break_events();
  EnergyLedger energy() const;
  double kinetic_energy() const;
  // Empty string if the state is healthy; otherwise what went wrong (NaN, runaway speed).
  std::string health_check() const;
  const char* kernel_name() const;

  // Checkpoints: take everything that evolves, and put it back into a Simulation built from
  // the same model (ModelError if the snapshot does not fit it: counts, dimension, stride).
  SimulationSnapshot snapshot() const;
  void restore(SimulationSnapshot snapshot);
  const std::vector<ForceSource>& force_sources() const { return force_sources_; }
  // True when the step applies the second half-kick inside the bond kernel.
  bool fused_kick() const;

private:
  Model model_;
  State state_;
  InverseMassTable inverse_mass_; // from model_.motion and mass_scale, fixed after set-up
  Contacts contacts_;
  std::vector<ForceSource> force_sources_;
  std::vector<std::uint8_t> over_break_;
  std::vector<BreakEvent> events_;
  std::vector<double> constrained_force_before_; // f on prescribed components at step start
  double initial_energy_ = 0;

  void apply_prescribed_velocities(double t);
  void kick_and_drift();
  void kick_and_drift_in_team();
  void kick_drift_bonds_and_kick();
  void compute_forces(double t); // f at time t (the new positions' time)
  void add_group_forces(double t);
  // f <- f + d, d = -alpha |f| sign(v) on every free component, with v the velocity of the
  // moment (v(t + dt/2) inside a step); books the damping work of the step when in_step.
  void apply_local_damping(bool in_step);
  std::vector<double> damping_force_; // d of the last evaluation, dim x n [N]
  bool in_step_ = false;
  // Mean position of each loaded group (for the work of the group forces).
  std::vector<Vec3> group_force_centroids() const;
  std::vector<Vec3> centroids_before_;   // at the step's start
  std::vector<Vec3> group_force_before_; // F(t) at the step's start [N]
  void compute_forces_and_kick(double t);
  void break_bonds();
  void kick();
  void record_constraint_forces(std::vector<double>& out) const;
  // Calls fn(constraint, particle, component) for every prescribed component, always in the
  // same order (constraints, then their group's particles, then components).
  template <class Fn> void for_each_prescribed(Fn&& fn) const {
    for (const VelocityConstraint& c : model_.constraints)
      for (std::uint32_t i : model_.groups[c.group].particles)
        for (int d = 0; d < state_.particles.dim; ++d)
          if (c.mask >> d & 1)
            fn(c, i, d);
  }
  void account_boundary_work();
};

} // namespace pm
