// The bond-force kernel: f_i = sum over intact slots of F(r)/r (x_i - x_j).
#pragma once

#include <cstdint>
#include <vector>

#include "bond_classes.hpp"
#include "bond_slots.hpp"
#include "particles.hpp"

namespace pm {

// Particles per kernel block. Force sums and break flags are formed per block, in a fixed
// order, so results do not depend on the thread count.
inline constexpr std::size_t kBlock = 256;

// Overwrites f with the bond forces. over_break[b] is set to 1 for every block b that holds
// a bond longer than its break length (checked for i < j only after the call).
void compute_bond_forces(const BondSlots& slots, const BondClassTable& classes, Particles& p,
                         std::vector<std::uint8_t>& over_break);

// Which kernel compute_bond_forces uses for this table: "fixed(7,14)" or "runtime".
const char* bond_kernel_name(const BondClassTable& classes);

// Potential energy of all intact bonds, each relative to its rest state: sum U(r) - U(r_rest) [J].
double bond_energy(const BondSlots& slots, const BondClassTable& classes, const Particles& p);

} // namespace pm
