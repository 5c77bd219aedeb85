// The inverse bridge: four-condition calibration of a single-phase lattice (a reconstruction;
// part I's own equations are not available, see doc/bridge.md).
//   (1) equilibrium at the spacing:  H = G r0^(q-p)  (each shell at its own rest length);
//   (2) stiffness:  the lattice's E equals the target, which fixes k and so G = k r^(p+1)/(q-p):
//         hex2d:  E = 2 k / (sqrt(3) t)                      =>  k = sqrt(3) E t / 2
//         bcc3d:  with rho2 = k2 / k1 and c1 = k1 / (sqrt(3) r0),
//                 C11 = c1 (1 + 3 rho2), C12 = C44 = c1,
//                 E100 = 9 rho2 (1 + rho2) c1 / (2 + 3 rho2),  nu100 = 1 / (2 + 3 rho2)
//                 =>  rho2 = (1/nu100 - 2)/3,  k1 = sqrt(3) r0 E (2 + 3 rho2) / (9 rho2 (1 +
//                 rho2));
//   (3) strength: the target tensile strength (weakest direction of the Cauchy-Born estimate,
//       strength.hpp) fixes the critical stretch s by a bracketed root find; a target equal to
//       the ideal strength gives the peak-force rule; one above it cannot be met;
//   (4) shape: (p, q) are given (e.g. (7, 13) from an LJ 12-6 MD model, or a closure q = 2p).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lattice_material.hpp"

namespace bridge {

struct CalibrationTarget {
  pm::LatticeKind lattice = pm::LatticeKind::Hex2D;
  double E = 0;         // [Pa] hex2d: plane-stress E; bcc3d: E along [100]
  double sigma_t = 0;   // [Pa] tensile strength (weakest lattice direction)
  double density = 0;   // [kg/m^3]
  double r0 = 0;        // [m]
  double thickness = 0; // [m] hex2d plate thickness; 0 means t = r0
  int p = 7, q = 14;
  std::optional<double> nu;          // hex2d: only 1/3 is possible; bcc3d: nu along [100]
  std::optional<double> next_ratio;  // bcc3d: k2 / k1 instead of nu (default: nu = 1/4, isotropic)
  std::optional<int> next_p, next_q; // bcc3d next-shell exponents (default p, q)
  std::string name = "rock-rock";
  std::string phase = "rock";
};

struct Calibration {
  LatticeMaterial material;
  double k = 0;              // nearest-shell stiffness [N/m]
  double k_next = 0;         // next-shell stiffness [N/m] (bcc3d)
  double ideal_strength = 0; // strength with break at the force peak [Pa]
  std::vector<std::string> notes;
};

// Throws std::invalid_argument saying why when a target cannot be met.
Calibration calibrate(const CalibrationTarget& t);

// The critical stretch s for which the lattice's tensile strength equals sigma_t [Pa]
// (material.bond.rule and critical_stretch are ignored). Throws above the ideal strength.
double critical_stretch_for_strength(const LatticeMaterial& m, double sigma_t);

} // namespace bridge
