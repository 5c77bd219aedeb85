// Engineering constants from a Cauchy-Born stiffness: the isotropic plate (hex2d) in its
// plane-stress and plane-strain readings, and the cubic crystal (bcc3d) with Born stability.
#pragma once

#include <string>

#include <Eigen/Dense>

namespace bridge {

// hex2d: C (Voigt 3x3, 3-D reading [Pa]) is isotropic: C11 = lambda + 2 mu, C12 = lambda,
// C66 = mu. With the closed forms lambda = mu = sqrt(3) k / (4 t):
//   plane stress (thin plate, sigma_zz = 0, the reading pm's 2-D runs stand for):
//     E = 4 mu (lambda + mu) / (lambda + 2 mu) = 2 k / (sqrt(3) t),  nu = lambda/(lambda + 2 mu) =
//     1/3 K_2D = lambda + mu (in-plane bulk modulus)
//   plane strain (the lattice as a slice of a body with eps_zz = 0; lambda, mu are 3-D Lame):
//     E = mu (3 lambda + 2 mu)/(lambda + mu) = 5 sqrt(3) k / (8 t),  nu = lambda/(2(lambda + mu)) =
//     1/4 K = lambda + 2 mu / 3
struct PlateConstants {
  double lambda = 0, mu = 0;      // [Pa]
  double E = 0, nu = 0, bulk = 0; // plane stress: E [Pa], nu [-], K_2D [Pa]
  double E_plane_strain = 0, nu_plane_strain = 0, bulk_plane_strain = 0;
  double anisotropy = 0; // |C11 - C22| + |2 C66 - (C11 - C12)|, relative to C11
};
PlateConstants plate_constants(const Eigen::MatrixXd& C);

// bcc3d: cubic symmetry, C11, C12, C44 [Pa]. With k1 (nearest, r0) and k2 (next, a):
//   C11 = k1 / (sqrt(3) r0) + sqrt(3) k2 / r0,  C12 = C44 = k1 / (sqrt(3) r0)
// (C12 = C44 is the Cauchy relation of central forces in a stress-free lattice).
struct CubicConstants {
  double C11 = 0, C12 = 0, C44 = 0;
  double shear_prime = 0;         // C' = (C11 - C12)/2 [Pa]
  double zener = 0;               // A = 2 C44 / (C11 - C12) [-] (infinite when C' = 0)
  double bulk = 0;                // K = (C11 + 2 C12)/3 [Pa]
  double E100 = 0;                // (C11 - C12)(C11 + 2 C12)/(C11 + C12) [Pa]
  double nu100 = 0;               // C12 / (C11 + C12) [-] (lateral strain under stress along [100])
  double E110 = 0, E111 = 0;      // directional Young's moduli [Pa] (0 if unstable)
  double shear_voigt = 0;         // (C11 - C12 + 3 C44)/5 [Pa]
  double shear_reuss = 0;         // 5 (C11 - C12) C44 / (4 C44 + 3 (C11 - C12)) [Pa]
  double E_hill = 0, nu_hill = 0; // isotropic (Hill) average [Pa], [-]
  bool stable = false;            // Born: C11 - C12 > 0, C11 + 2 C12 > 0, C44 > 0
  std::string stability;          // "stable" or which criterion fails and why
};
CubicConstants cubic_constants(const Eigen::MatrixXd& C);

// Young's modulus along unit direction n from a Voigt stiffness (2-D: plane stress) [Pa].
double directional_young(const Eigen::MatrixXd& C, const Eigen::Vector3d& n);

} // namespace bridge
