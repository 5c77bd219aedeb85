#include "simulation.hpp"

#include <cmath>
#include <sstream>

#include "bond_forces.hpp"
#include "errors.hpp"

namespace pm {

namespace {
// Model::mass_scale: empty, or one positive finite factor per particle.
void check_mass_scale(const std::vector<double>& s, std::size_t n) {
  if (s.empty())
    return;
  if (s.size() != n)
    throw ModelError("mass_scale holds " + std::to_string(s.size()) + " values for " +
                     std::to_string(n) + " particles");
  for (std::size_t i = 0; i < n; ++i)
    if (!(std::isfinite(s[i]) && s[i] > 0))
      throw ModelError("mass_scale of particle " + std::to_string(i) +
                       " is not a positive finite number");
}
} // namespace

Simulation::Simulation(Model model, State state)
    : model_(std::move(model)), state_(std::move(state)),
      inverse_mass_(model_.motion.data(), model_.motion.size(), state_.particles.dim,
                    model_.mass_scale) {
  check_mass_scale(model_.mass_scale, state_.particles.size());
  model_.classes.finalize();
  contacts_ = Contacts(model_.contacts, state_.particles, state_.slots);
  force_sources_.push_back(ForceSource::Bonds);
  if (contacts_.settings().mode != ContactMode::Off)
    force_sources_.push_back(ForceSource::Contacts);
  if (!model_.group_forces.empty())
    force_sources_.push_back(ForceSource::GroupForces);
  if (model_.local_damping > 0)
    force_sources_.push_back(ForceSource::LocalDamping);
  compute_forces(state_.time);
  record_constraint_forces(constrained_force_before_);
  const EnergyLedger e = energy();
  initial_energy_ = e.kinetic + e.bond + e.contact;
}

void Simulation::step() {
  const double dt = model_.dt;
  record_constraint_forces(constrained_force_before_);
  if (!model_.group_forces.empty()) { // for the work of the group forces
    centroids_before_ = group_force_centroids();
    group_force_before_.clear();
    for (const GroupForce& g : model_.group_forces)
      group_force_before_.push_back(
          {g.force[0](state_.time), g.force[1](state_.time), g.force[2](state_.time)});
  }
  apply_prescribed_velocities(state_.time + 0.5 * dt); // v on prescribed components
  if (fused_kick()) {
    kick_drift_bonds_and_kick(); // all of the next three, in one parallel region
  } else {
    kick_and_drift(); // v += dt/2 f/m; x += dt v
    in_step_ = true;
    compute_forces_and_kick(state_.time + dt); // every force source; v += dt/2 f/m
    in_step_ = false;
  }
  state_.time += dt;
  ++state_.step;
  break_bonds();           // flagged by the force evaluation
  account_boundary_work(); // work of the prescribed motion
}

void Simulation::apply_prescribed_velocities(double t) {
  Particles& p = state_.particles;
  for_each_prescribed([&](const VelocityConstraint& c, std::uint32_t i, int d) {
    const double v_new = c.velocity[d](t);
    const double m = particle_mass(model_, p, i);
    // The kinetic energy the constraint injects by changing the velocity.
    state_.boundary_work += 0.5 * m * (v_new * v_new - p.v[d][i] * p.v[d][i]);
    p.v[d][i] = v_new;
  });
}

// Work-shared over the calling team (or run by the one thread of serial code); no barrier at
// the end. The static schedule gives every thread the same particles in each component's
// loop, so no barrier is needed between them.
void Simulation::kick_and_drift_in_team() {
  Particles& p = state_.particles;
  const double dt = model_.dt, h = 0.5 * model_.dt;
  const std::size_t n = p.size();
  const std::uint8_t* m = p.motion.data();
  const double* ip = inverse_mass_.particle.data(); // 1 / mass_scale, or empty
  const bool per_particle = !inverse_mass_.particle.empty();
  for (int d = 0; d < p.dim; ++d) {
    const double* w = inverse_mass_.table[d].data();
    double* x = p.x[d].data();
    double* v = p.v[d].data();
    const double* f = p.f[d].data();
    if (per_particle) {
#pragma omp for simd schedule(static) nowait
      for (std::size_t i = 0; i < n; ++i) {
        v[i] += h * f[i] * (w[m[i]] * ip[i]);
        x[i] += dt * v[i];
      }
    } else {
#pragma omp for simd schedule(static) nowait
      for (std::size_t i = 0; i < n; ++i) {
        v[i] += h * f[i] * w[m[i]];
        x[i] += dt * v[i];
      }
    }
  }
}

void Simulation::kick_and_drift() {
#pragma omp parallel if (state_.particles.size() >= kMinParallelItems)
  kick_and_drift_in_team();
}

// The step's parallel work when bonds are the only force source: one parallel region per
// step instead of two (a region costs ~3 us with 2 threads here, and on a busy machine every
// fork and join is a chance to wait for a descheduled thread). One barrier between the drift
// (which moves every particle) and the bond pass (which reads the partners' positions).
// Each particle's arithmetic is the same as in kick_and_drift + compute_forces_and_kick.
void Simulation::kick_drift_bonds_and_kick() {
  const std::size_t n = state_.particles.size();
  over_break_.resize((n + kBlock - 1) / kBlock); // every entry is written by the bond pass
#pragma omp parallel if (n >= kMinParallelItems)
  {
    kick_and_drift_in_team();
#pragma omp barrier
    compute_bond_forces_and_kick_in_team(state_.slots, model_.classes, state_.particles,
                                         over_break_, inverse_mass_, 0.5 * model_.dt);
  }
}

void Simulation::kick() {
  Particles& p = state_.particles;
  const double h = 0.5 * model_.dt;
  const std::size_t n = p.size();
  const std::uint8_t* m = p.motion.data();
  const double* ip = inverse_mass_.particle.data(); // 1 / mass_scale, or empty
  const bool per_particle = !inverse_mass_.particle.empty();
#pragma omp parallel if (n >= kMinParallelItems)
  for (int d = 0; d < p.dim; ++d) {
    const double* w = inverse_mass_.table[d].data();
    double* v = p.v[d].data();
    const double* f = p.f[d].data();
    if (per_particle) {
#pragma omp for simd schedule(static) nowait
      for (std::size_t i = 0; i < n; ++i)
        v[i] += h * f[i] * (w[m[i]] * ip[i]);
    } else {
#pragma omp for simd schedule(static) nowait
      for (std::size_t i = 0; i < n; ++i)
        v[i] += h * f[i] * w[m[i]];
    }
  }
}

bool Simulation::fused_kick() const {
  return force_sources_.size() == 1 && force_sources_[0] == ForceSource::Bonds;
}

// When bonds are the only force source their forces are final as soon as the bond kernel has
// them, so the kernel applies the half-kick per block while f is in registers (saves a pass
// over f, v).
void Simulation::compute_forces_and_kick(double t) {
  if (fused_kick()) {
    compute_bond_forces_and_kick(state_.slots, model_.classes, state_.particles, over_break_,
                                 inverse_mass_, 0.5 * model_.dt);
    return;
  }
  compute_forces(t);
  kick();
}

void Simulation::compute_forces(double t) {
  for (ForceSource source : force_sources_)
    switch (source) {
    case ForceSource::Bonds: // overwrites f, so it comes first
      compute_bond_forces(state_.slots, model_.classes, state_.particles, over_break_);
      break;
    case ForceSource::Contacts: // in a step the friction history advances by dt
      state_.friction_energy +=
          contacts_.add_forces(state_.particles, state_.slots, in_step_ ? model_.dt : 0.0);
      break;
    case ForceSource::GroupForces:
      add_group_forces(t);
      break;
    case ForceSource::LocalDamping:
      apply_local_damping(in_step_);
      break;
    }
}

// Local non-viscous damping (Cundall's, as in PFC and YADE): d = -alpha |f| sign(v) per
// particle and component, added to f after every other source, with v the velocity at the
// evaluation (v(t + dt/2), the drift's velocity, inside a step; v(0) in the constructor). The
// damped f then drives both half-kicks, like any force. sign(0) = 0; prescribed components
// (inverse mass 0) are not damped, so their constraint force and work are unchanged.
// The work of d is booked like the boundary work, trapezoid over the step:
//   W_d = dt sum v(t + dt/2) . (d(t) + d(t + dt)) / 2   (<= 0 while no velocity reverses),
// and damped_energy -= W_d, so kinetic + potential + damped - work = initial closes to the
// integrator's O(dt^2). Per-block partial sums in a fixed order: the same for any thread count.
void Simulation::apply_local_damping(bool in_step) {
  Particles& p = state_.particles;
  const std::size_t n = p.size();
  const int dim = p.dim;
  const double alpha = model_.local_damping, dt = model_.dt;
  const std::uint8_t* m = p.motion.data();
  damping_force_.resize(std::size_t(dim) * n, 0.0);
  const std::size_t nblocks = (n + kBlock - 1) / kBlock;
  std::vector<double> partial(nblocks, 0.0);
#pragma omp parallel for schedule(static) if (n >= kMinParallelItems)
  for (std::size_t b = 0; b < nblocks; ++b) {
    double w = 0.0;
    for (int d = 0; d < dim; ++d) {
      const double* im = inverse_mass_.table[d].data();
      double* f = p.f[d].data();
      const double* v = p.v[d].data();
      double* dd = damping_force_.data() + std::size_t(d) * n;
      for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
        const double s = im[m[i]] == 0.0 ? 0.0 : (v[i] > 0.0) - (v[i] < 0.0);
        const double di = -alpha * std::abs(f[i]) * s;
        w += v[i] * (dd[i] + di);
        dd[i] = di;
        f[i] += di;
      }
    }
    partial[b] = w;
  }
  if (!in_step)
    return; // the first evaluation: d(0) only
  double w = 0.0;
  for (double x : partial)
    w += x; // fixed order
  state_.damped_energy -= 0.5 * dt * w;
}

// Each particle of the group gets F(t) / n on the loaded components.
void Simulation::add_group_forces(double t) {
  Particles& p = state_.particles;
  for (const GroupForce& g : model_.group_forces) {
    const auto& members = model_.groups[g.group].particles;
    for (int d = 0; d < p.dim; ++d)
      if (g.mask >> d & 1) {
        const double share = g.force[d](t) / double(members.size());
        for (std::uint32_t i : members)
          p.f[d][i] += share;
      }
  }
}

std::vector<Vec3> Simulation::group_force_centroids() const {
  std::vector<Vec3> c;
  const Particles& p = state_.particles;
  for (const GroupForce& g : model_.group_forces) {
    Vec3 x{0, 0, 0};
    const auto& members = model_.groups[g.group].particles;
    for (std::uint32_t i : members)
      for (int d = 0; d < p.dim; ++d)
        x[d] += p.x[d][i];
    for (int d = 0; d < p.dim; ++d)
      x[d] /= double(members.size());
    c.push_back(x);
  }
  return c;
}

void Simulation::break_bonds() {
  const std::size_t before = events_.size();
  state_.broken_energy += break_overstretched_bonds(state_.slots, model_.classes, state_.particles,
                                                    over_break_, state_.time, state_.step, events_);
  state_.broken_bonds += events_.size() - before;
}

void Simulation::record_constraint_forces(std::vector<double>& out) const {
  out.clear();
  const Particles& p = state_.particles;
  for_each_prescribed(
      [&](const VelocityConstraint&, std::uint32_t i, int d) { out.push_back(p.f[d][i]); });
}

// The constraint force on a prescribed component is m a - f; its work over the step is
// m a v dt (already booked as the kinetic-energy change in apply_prescribed_velocities)
// minus f v dt, with f averaged over the step (trapezoid).
void Simulation::account_boundary_work() {
  const Particles& p = state_.particles;
  std::size_t k = 0;
  double w = 0.0;
  for_each_prescribed([&](const VelocityConstraint&, std::uint32_t i, int d) {
    w -= model_.dt * p.v[d][i] * 0.5 * (constrained_force_before_[k++] + p.f[d][i]);
  });
  // Group forces: each particle carries F / n, so the work is F . (shift of the group's mean
  // position), with F averaged over the step (trapezoid, as the Verlet update implies).
  if (!model_.group_forces.empty()) {
    const std::vector<Vec3> now = group_force_centroids();
    for (std::size_t g = 0; g < model_.group_forces.size(); ++g) {
      const GroupForce& gf = model_.group_forces[g];
      for (int d = 0; d < p.dim; ++d)
        if (gf.mask >> d & 1)
          w += 0.5 * (group_force_before_[g][d] + gf.force[d](state_.time)) *
               (now[g][d] - centroids_before_[g][d]);
    }
  }
  state_.boundary_work += w;
}

std::vector<BreakEvent> Simulation::take_break_events() {
  std::vector<BreakEvent> out;
  out.swap(events_);
  return out;
}

double Simulation::kinetic_energy() const {
  const Particles& p = state_.particles;
  const std::size_t n = p.size();
  const std::size_t nblocks = (n + kBlock - 1) / kBlock;
  std::vector<double> partial(nblocks, 0.0);
#pragma omp parallel for schedule(static) if (n >= kMinParallelItems)
  for (std::size_t b = 0; b < nblocks; ++b) {
    double e = 0.0;
    for (std::size_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) {
      double v2 = 0.0;
      for (int d = 0; d < p.dim; ++d)
        v2 += p.v[d][i] * p.v[d][i];
      e += 0.5 * particle_mass(model_, p, i) * v2;
    }
    partial[b] = e;
  }
  double total = 0.0;
  for (double e : partial)
    total += e;
  return total;
}

EnergyLedger Simulation::energy() const {
  EnergyLedger e;
  e.kinetic = kinetic_energy();
  e.bond = bond_energy(state_.slots, model_.classes, state_.particles);
  e.contact = contacts_.energy(state_.particles, state_.slots);
  e.broken = state_.broken_energy;
  e.work = state_.boundary_work;
  e.damped = state_.damped_energy;
  e.friction = state_.friction_energy;
  e.initial = initial_energy_;
  return e;
}

std::string Simulation::health_check() const {
  const Particles& p = state_.particles;
  // A particle moving half a lattice spacing in one step means the integration has failed.
  const double v_limit = 0.5 * model_.r0 / model_.dt;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int d = 0; d < p.dim; ++d) {
      if (!std::isfinite(p.x[d][i]) || !std::isfinite(p.v[d][i])) {
        std::ostringstream s;
        s << "particle " << i << " has a non-finite position or velocity at t = " << state_.time
          << " s (step " << state_.step << ")";
        return s.str();
      }
      if (std::abs(p.v[d][i]) > v_limit) {
        std::ostringstream s;
        s << "particle " << i << " moves " << std::abs(p.v[d][i]) * model_.dt / model_.r0
          << " r0 per step at t = " << state_.time << " s (step " << state_.step
          << "): the time step is too large for this loading";
        return s.str();
      }
    }
  return {};
}

const char* Simulation::kernel_name() const {
  return bond_kernel_name(model_.classes);
}

SimulationSnapshot Simulation::snapshot() const {
  SimulationSnapshot s;
  s.state = state_;
  s.initial_energy = initial_energy_;
  s.constrained_force_before = constrained_force_before_;
  s.over_break = over_break_;
  s.contacts = contacts_.save();
  s.damping_force = damping_force_;
  s.mass_scale = model_.mass_scale;
  return s;
}

void Simulation::restore(SimulationSnapshot s) {
  const Particles& now = state_.particles;
  const Particles& p = s.state.particles;
  if (p.dim != now.dim || p.size() != now.size() || s.state.slots.stride != state_.slots.stride ||
      s.state.slots.neighbour.size() != state_.slots.neighbour.size())
    throw ModelError("the checkpoint does not fit this model: " + std::to_string(p.size()) +
                     " particles in " + std::to_string(p.dim) + "-D against " +
                     std::to_string(now.size()) + " in " + std::to_string(now.dim) + "-D");
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.motion[i] >= model_.motion.size() || p.phase[i] >= model_.phase_names.size())
      throw ModelError("the checkpoint's particle " + std::to_string(i) +
                       " has a motion class or phase this model does not have");
  // The same particle numbering: each particle's bond count at t = 0 must be this model's.
  // (A random network's numbering changed once, to sort slot blocks by bond count: a
  // checkpoint made before that would otherwise restart on a shuffled model.)
  if (s.state.slots.initial_count.size() == state_.slots.initial_count.size())
    for (std::size_t i = 0; i < p.size(); ++i)
      if (s.state.slots.initial_count[i] != state_.slots.initial_count[i])
        throw ModelError(
            "the checkpoint does not fit this model: its particle " + std::to_string(i) + " had " +
            std::to_string(s.state.slots.initial_count[i]) + " bonds at t = 0, this model's has " +
            std::to_string(state_.slots.initial_count[i]) +
            " (a checkpoint of another case, or of a random network made by an "
            "older pmfrag, whose particles were numbered differently)");
  check_mass_scale(s.mass_scale, p.size());
  for (std::uint8_t c : s.state.slots.bond_class)
    if (c >= model_.classes.size())
      throw ModelError("the checkpoint holds a bond class this model does not have");
  if (contacts_.friction())
    for (int d = 0; d < 3; ++d)
      if (s.contacts.shear[d].size() != s.contacts.list.pair_i.size())
        throw ModelError("the checkpoint holds no friction history, but this case has contact "
                         "friction ([contacts] friction)");
  state_ = std::move(s.state);
  initial_energy_ = s.initial_energy;
  constrained_force_before_ = std::move(s.constrained_force_before);
  over_break_ = std::move(s.over_break);
  contacts_.restore(s.contacts);
  if (model_.local_damping > 0 &&
      s.damping_force.size() != std::size_t(state_.particles.dim) * state_.particles.size())
    throw ModelError("the checkpoint holds no local-damping forces, but this case damps");
  damping_force_ = std::move(s.damping_force);
  // The checkpoint's masses replace the rebuilt model's: a model whose mass_scale was set
  // after building (not from the case) restarts with the masses it ran with.
  if (s.mass_scale != model_.mass_scale) {
    model_.mass_scale = std::move(s.mass_scale);
    inverse_mass_ = InverseMassTable(model_.motion.data(), model_.motion.size(),
                                     state_.particles.dim, model_.mass_scale);
  }
  events_.clear();
}

} // namespace pm
