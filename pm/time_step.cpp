#include "time_step.hpp"

#include <cmath>
#include <sstream>

#include "errors.hpp"

namespace pm {

double contact_stiffness_in_bound(const Model& model) {
  return model.contacts.mode == ContactMode::Off ? 0.0 : model.contacts.law.stiffness;
}

TimeStepChoice choose_time_step(const Model& model, const State& state, const TimeStepSpec& spec) {
  if (!(spec.safety > 0 && spec.safety <= 1))
    throw ModelError("time step safety factor must lie in (0, 1]", "time_step.safety");
  if (!(spec.max_compression >= 0 && spec.max_compression < 1))
    throw ModelError("max_compression must lie in [0, 1)");
  TimeStepChoice c;
  c.contact_stiffness = contact_stiffness_in_bound(model);
  const Particles& p = state.particles;
  bool any_bond = false;
  for (std::size_t i = 0; i < p.size() && !any_bond; ++i)
    any_bond = state.slots.initial_count[i] > 0;
  if (!any_bond && c.contact_stiffness == 0)
    throw ModelError("the specimen has " + std::to_string(p.size()) +
                         " particle(s) and no bond: nothing bounds the time step (a specimen "
                         "needs at least two neighbouring particles)",
                     "specimen");
  c.stable = stable_time_step(state.slots, model.classes, p, model.motion, model.mass_scale,
                              spec.max_compression, c.contact_stiffness);
  if (!(std::isfinite(c.stable.bound) && c.stable.bound > 0)) {
    std::ostringstream s;
    s << "the stable time step bound is " << c.stable.bound
      << " s (stiffness or mass out of range): no finite positive step is stable";
    throw ModelError(s.str());
  }
  c.dt = spec.dt ? *spec.dt : spec.safety * c.stable.bound;
  if (!(std::isfinite(c.dt) && c.dt > 0)) {
    std::ostringstream s;
    s << "dt = " << c.dt << " s: expected a positive finite time step";
    throw ModelError(s.str(), "time_step.dt");
  }
  if (c.dt > c.stable.bound) {
    std::ostringstream s;
    s.precision(6);
    s << "dt = " << c.dt << " s exceeds the stable bound " << c.stable.bound
      << " s (Gershgorin, bonds at " << 1 - spec.max_compression << " r_rest"
      << (c.contact_stiffness > 0 ? ", contacts included" : "") << "); use dt <= " << c.stable.bound
      << " s or drop dt to get safety * bound";
    throw ModelError(s.str(), "time_step.dt");
  }
  return c;
}

} // namespace pm
