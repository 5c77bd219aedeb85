// The contact law between non-bonded particles: repulsive only, from a potential, continuous.
//   U(r) = k_c (r_a - r)^2 / 2 and F(r) = k_c (r_a - r) for r < r_a, both 0 for r >= r_a,
// with activation distance r_a [m] and contact stiffness k_c [N/m]. F is continuous at r_a
// (it vanishes there), so energy is conserved by the integrator to the usual O(dt^2).
#pragma once

namespace pm {

struct ContactLaw {
  double activation = 0.0; // r_a [m]
  double stiffness = 0.0;  // k_c [N/m]

  double force(double r) const { return r < activation ? stiffness * (activation - r) : 0.0; }
  double potential(double r) const {
    const double d = activation - r;
    return r < activation ? 0.5 * stiffness * d * d : 0.0;
  }
};

} // namespace pm
