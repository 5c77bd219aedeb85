// The Cauchy-Born rule as a general lattice sum over the bonds of one site. Under a
// homogeneous deformation with Green-Lagrange strain E, a bond of rest vector R has length
//   r(E) = sqrt(R . (I + 2E) R),
// and the strain-energy density per reference volume is (each bond shared by two sites)
//   W(E) = 1/(2 V) sum_b [U_b(r_b) - U_b(|R_b|)]                               [J/m^3]
// with V the volume per site (2-D: area per site times thickness, so 2-D values are read
// as 3-D stresses in a plate of thickness t). With F = -dU/dr and k = -dF/dr,
//   S_ij    = dW/dE_ij  = 1/(2V) sum_b (-F(r)/r) R_i R_j                         [Pa]
//   C_ijkl  = d2W/dE dE = 1/(2V) sum_b (k(r) + F(r)/r) R_i R_j R_k R_l / r^2    [Pa]
// (second Piola-Kirchhoff stress and its tangent). The F/r term is the pre-stress term;
// in pm every bond sits at its rest length at t = 0 (each shell's H is chosen for that
// shell's rest length), so at E = 0 it vanishes and
//   C_ijkl = 1/(2V) sum_b k_b |R_b|^2 n_i n_j n_k n_l.
#pragma once

#include <Eigen/Dense>

#include "lattice_material.hpp"

namespace bridge {

struct CauchyBornState {
  double energy_density = 0; // W [J/m^3]
  Eigen::VectorXd stress;    // S in Voigt form [Pa] (size 3 in 2-D, 6 in 3-D)
  Eigen::MatrixXd tangent;   // C in Voigt form [Pa], against engineering-shear strains
};

// One site's bonds with their resolved laws (a pre-computed form of a LatticeMaterial).
struct BondSum {
  int dim = 2;
  double volume = 0;                  // V per site [m^3]
  std::vector<Eigen::Vector3d> R;     // rest vectors [m]
  std::vector<pm::PowerLaw> law;      // per bond
  std::vector<double> rest;           // |R| [m]
  std::vector<double> critical;       // critical length (break or peak) [m]
  std::vector<int> shell;             // neighbour shell of each bond
  std::vector<bool> critical_is_peak; // critical length is r_m (not a shorter break length)
};

BondSum make_bond_sum(const LatticeMaterial& m);
// The same bonds expressed in a rotated frame: R' = Q R (Q orthogonal).
BondSum rotated(const BondSum& s, const Eigen::Matrix3d& Q);

// W, S and C at Green strain E (symmetric; 2-D uses the upper-left 2x2 block).
CauchyBornState cauchy_born(const BondSum& s, const Eigen::Matrix3d& E);
// The small-strain stiffness C at E = 0 [Pa], Voigt form.
Eigen::MatrixXd elastic_stiffness(const LatticeMaterial& m);
// The same, as 2-D (per unit plate width) values [N/m] = C * t. Hex only.
Eigen::MatrixXd elastic_stiffness_2d(const LatticeMaterial& m);

// Green strain from engineering Voigt strain, and back.
Eigen::Matrix3d strain_from_voigt(int dim, const Eigen::VectorXd& gamma);

} // namespace bridge
