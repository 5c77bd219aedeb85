// The one place that decides a run's time step: the Gershgorin stable bound of the model
// (bonds at their most compressed expected length, plus the contact stiffness when contacts
// are on) and dt = safety * bound, or an explicit dt checked against the bound.
#pragma once

#include <optional>

#include "model.hpp"
#include "stable_time_step.hpp"

namespace pm {

struct TimeStepSpec {
  double safety = 0.5;          // dt = safety * bound, in (0, 1]
  double max_compression = 0.1; // smallest expected bond length (1 - c) r_rest, in [0, 1)
  std::optional<double> dt;     // explicit dt [s]; must not exceed the bound
};

struct TimeStepChoice {
  double dt = 0;                // [s]
  StableStep stable;            // the bound and where it comes from
  double contact_stiffness = 0; // [N/m] that entered the bound (0: contacts off)
  double margin() const { return stable.bound / dt; }
};

// The contact stiffness that limits the step: the contact law's when contacts are on, else 0.
double contact_stiffness_in_bound(const Model& model);

// Throws ModelError if the model has nothing that bounds the step (no bond, no contact), if
// the bound is not a positive finite number, or if an explicit dt exceeds it.
TimeStepChoice choose_time_step(const Model& model, const State& state, const TimeStepSpec& spec);

} // namespace pm
