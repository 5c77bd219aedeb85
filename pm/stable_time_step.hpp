// The stable time step of velocity Verlet: dt < 2 / omega_max. omega_max is bounded by
// Gershgorin's theorem on the mass-weighted stiffness matrix of central springs,
//   omega_max^2 <= max_i 2 sum_j k_ij / m_i,
// with each bond's stiffness k = -F'(r) taken at the smallest expected length
// r_min = (1 - max_compression) r_rest (the law stiffens steeply in compression; a bond's
// weight w multiplies it), plus the contact stiffness once per particle when contacts are on,
// and m_i the particle's own mass (its class's times Model::mass_scale[i]; empty: 1).
#pragma once

#include <cstdint>
#include <vector>

#include "bond_classes.hpp"
#include "bond_slots.hpp"
#include "particles.hpp"

namespace pm {

struct StableStep {
  double bound = 0;     // 2 / omega_max [s]
  double omega_max = 0; // Gershgorin bound [rad/s]
  double max_compression = 0;
  std::uint32_t limiting_particle = 0;
};

StableStep stable_time_step(const BondSlots& slots, const BondClassTable& classes,
                            const Particles& p, const std::vector<MotionClass>& motion,
                            const std::vector<double>& mass_scale, double max_compression,
                            double contact_stiffness);

} // namespace pm
