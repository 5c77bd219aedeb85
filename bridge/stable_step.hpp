// The stable time step of velocity Verlet for a lattice material, matching
// pm::stable_time_step: dt < 2 / omega_max with the Gershgorin bound
//   omega_max^2 <= 2 sum_b k_b(r_min) / m,   r_min = (1 - max_compression) r_rest,
// for a particle with its full set of bonds (pm takes the maximum over particles, which an
// interior particle attains). Beside it, the exact lattice maximum: the largest eigenvalue
// over the Brillouin zone of the dynamical matrix (central springs, each of stiffness k_b)
//   D(q) = (1/m) sum_b k_b (1 - cos(q . R_b)) n_b n_b^T,
// sampled on a grid in reciprocal coordinates that contains the zone-boundary points
// (hex: max at the M point, omega_max^2 = 6 k / m, against Gershgorin's 12 k / m).
#pragma once

#include "lattice_material.hpp"

namespace bridge {

struct StableStepEstimate {
  double mass = 0;             // particle mass [kg]
  double max_compression = 0;  // [-]
  double safety = 0;           // [-]
  double omega_gershgorin = 0; // [rad/s]
  double bound = 0;            // 2 / omega_gershgorin [s], equal to pm::stable_time_step's bound
  double dt = 0;               // safety * bound [s]
  double omega_exact = 0;      // lattice maximum of D(q) [rad/s]
  double exact_bound = 0;      // 2 / omega_exact [s]
};

StableStepEstimate stable_step(const LatticeMaterial& m, double max_compression, double safety);

} // namespace bridge
