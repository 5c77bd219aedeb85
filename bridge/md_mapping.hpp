// From an MD Lennard-Jones 12-6 model to a centimetre-scale PM lattice.
// LJ: U(r) = 4 eps [(sigma/r)^12 - (sigma/r)^6], so F = -dU/dr = -G/r^7 + H/r^13 with
//   (p, q) = (7, 13),  G = 24 eps sigma^6 [N m^7],  H = 48 eps sigma^12 [N m^13],
//   r_eq = 2^(1/6) sigma,  k = -F'(r_eq) = 6 G / r_eq^8 = 72 eps / (2^(1/3) sigma^2).
// The MD lattice (hex2d: a monolayer read as a plate of thickness r_eq; bcc3d: the LJ law on
// the nearest shell, a stated next-shell ratio k2/k1 on the second, as in pm) is scaled to
// spacing r0 with the length factor s = r0 / r_eq holding fixed the (p, q), the density, every
// strain (rest-length ratios, peak strain) and every stress. Then E, nu, sigma_t/E and the
// wave speeds are unchanged and
//   k_PM = s k_MD (C ~ k / r0, thickness scales with r0),  m_PM = s^3 m_MD,
//   G_PM = s^(p+2) G_MD,  energies x s^3,  times x s (wave speed fixed).
#pragma once

#include <vector>

#include "lattice_material.hpp"

namespace bridge {

struct LjModel {
  double epsilon = 0; // well depth [J]
  double sigma = 0;   // [m]
  double mass = 0;    // atomic mass [kg]
};

struct MdMapping {
  pm::PowerLaw md_law;     // (7, 13) with G, H from eps, sigma
  double md_spacing = 0;   // r_eq [m]
  double scale = 0;        // s = r0 / r_eq [-]
  LatticeMaterial md;      // the MD lattice as a lattice material
  LatticeMaterial pm;      // the scaled PM lattice
  double time_scale = 0;   // s: PM times per MD time
  double energy_scale = 0; // s^3
};

// next_ratio: bcc3d next-shell k2/k1 (default 2/3: isotropic). Break rule: peak force.
MdMapping map_lj_to_pm(const LjModel& md, pm::LatticeKind lattice, double r0,
                       double next_ratio = 2.0 / 3.0);

} // namespace bridge
