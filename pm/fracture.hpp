// Irreversible bond breaking: after each force evaluation, every intact bond longer than its
// class's break length is broken, in ascending (particle, slot) order, and recorded.
#pragma once

#include <cstdint>
#include <vector>

#include "bond_classes.hpp"
#include "bond_slots.hpp"
#include "particles.hpp"

namespace pm {

struct BreakEvent {
  double time = 0; // [s]
  std::uint64_t step = 0;
  std::uint32_t i = 0, j = 0; // particles, i < j
  std::uint32_t slot = 0;     // slot of the bond in i's row (k in [0, stride))
  std::uint8_t bond_class = 0;
  Vec3 midpoint{};    // [m]
  double stretch = 0; // r / r_rest at breaking [-]
  double energy = 0;  // U(r) - U(r_rest) of the bond when it broke [J]
};

// Breaks the bonds flagged by the kernel's per-block over_break flags. Appends events to
// `events` and returns the total bond energy released [J].
double break_overstretched_bonds(BondSlots& slots, const BondClassTable& classes,
                                 const Particles& p, const std::vector<std::uint8_t>& over_break,
                                 double time, std::uint64_t step, std::vector<BreakEvent>& events);

} // namespace pm
