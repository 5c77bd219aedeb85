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
inline constexpr std::size_t kBlock = kSlotBlock;

// Below this many particles (or pairs) a loop runs on the calling thread: an OpenMP parallel
// region costs about 3 us on this 2-core machine kind (bench/), more than such a loop takes,
// and on a busy machine a lock-stepped thread pair is far slower still. Results are the same
// either way (every particle's sum has a fixed order).
inline constexpr std::size_t kMinParallelItems = 4096;

// Overwrites f with the bond forces. over_break[b] is set to 1 for every block b that holds
// a bond longer than its break length (checked for i < j only after the call).
void compute_bond_forces(const BondSlots& slots, const BondClassTable& classes, Particles& p,
                         std::vector<std::uint8_t>& over_break);

// The same, and then the second half-kick of velocity Verlet, v += half_dt f / m, applied to
// each block while its forces are still in registers or L1 (one pass over memory fewer).
// Only valid when no other force is added after the bonds' (contacts off). The result does
// not depend on the thread count.
void compute_bond_forces_and_kick(const BondSlots& slots, const BondClassTable& classes,
                                  Particles& p, std::vector<std::uint8_t>& over_break,
                                  const InverseMassTable& inverse_mass, double half_dt);

// compute_bond_forces_and_kick as a work-sharing loop of the calling team, for a caller that
// already is in a parallel region (one region per step). over_break must hold one entry per
// block; ends without a barrier.
void compute_bond_forces_and_kick_in_team(const BondSlots& slots, const BondClassTable& classes,
                                          Particles& p, std::vector<std::uint8_t>& over_break,
                                          const InverseMassTable& inverse_mass, double half_dt);

// Which kernel compute_bond_forces uses for this table: "fixed" (every class has the same
// law among force_law.hpp's kCompiledExponents: that law's compile-time kernel), "mixed"
// (several laws, all compiled: each chunk of 8 particles, or row of the generic kernel, whose
// bonds share a law runs that law's fixed code; chunks at interfaces evaluate each bond with
// its own law) or "runtime" (some class's law has no compiled kernel: its bonds use
// square-and-multiply with run-time exponents, the other classes' as in "mixed").
const char* bond_kernel_name(const BondClassTable& classes);
// The instruction set of the fixed-exponent kernel in this build: "avx512" (explicit SIMD,
// needs AVX-512F/BW/VL at compile time, e.g. -march=native on Zen 4/5) or "generic".
const char* bond_kernel_isa();

// Potential energy of all intact bonds, each relative to its rest state: sum U(r) - U(r_rest) [J].
double bond_energy(const BondSlots& slots, const BondClassTable& classes, const Particles& p);

} // namespace pm
