// Boundary conditions: groups of particles whose velocity components are prescribed
// (fixed supports, prescribed velocity, prescribed acceleration), and initial velocities.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "time_function.hpp"

namespace pm {

struct Group {
  std::string name;
  std::vector<std::uint32_t> particles; // ascending
};

// The listed components of every particle of a group follow velocity(t) [m/s]. A fixed
// support is velocity 0 on every component; an acceleration history a(t) is prescribed as
// v(t) = v(0) + integral of a.
struct VelocityConstraint {
  std::string name;      // for reports
  std::size_t group = 0; // index into the model's groups
  std::uint8_t mask = 0; // bit c: component c prescribed
  std::array<TimeFunction, 3> velocity{TimeFunction::constant(0), TimeFunction::constant(0),
                                       TimeFunction::constant(0)};
};

// A total force F(t) [N] on the listed components, spread equally over a group's particles
// (each gets F / n): a specimen loaded by a force instead of a prescribed motion.
struct GroupForce {
  std::string name;      // for reports
  std::size_t group = 0; // index into the model's groups
  std::uint8_t mask = 0; // bit c: component c loaded
  std::array<TimeFunction, 3> force{TimeFunction::constant(0), TimeFunction::constant(0),
                                    TimeFunction::constant(0)};
};

// Sets the velocity of a group's particles at t = 0 (the drop weight's -200 m/s).
struct InitialVelocity {
  std::size_t group = 0;
  std::uint8_t mask = 0;
  std::array<double, 3> value{}; // [m/s]
};

} // namespace pm
