// Effective Young's modulus of a finite hex2d specimen, computed with pm's own model builder
// and force laws. A rectangular specimen of nx sites per row and ny rows is built by
// pm::build_model; the linearised bond network (stiffness k_b = -F'(r_rest) of each pm bond
// class along its rest direction n_b, i.e. K_b = k_b n_b n_b^T) is assembled and solved for a
// static uniaxial-stress test: the first and last particle of every row (the grips) get the
// x-displacement u_x = eps x of a homogeneous strain eps, one grip particle is held in y
// (rigid-body mode), all other displacements - including the grips' lateral ones - relax
// freely. Then
//   E_eff = F / (ny h t eps)        F: x-reaction on the right grip, h = sqrt(3)/2 r0,
// the nominal height ny h being the area the rows represent. The specimen loses stiffness
// through its free top and bottom rows (each surface site has 4 of 6 bonds), so E_eff
// approaches the Cauchy-Born E from below as ~ 1 - c/ny. As a check, the deformed positions
// are handed to pm::bond_energy: E_energy = 2 U / (eps^2 L ny h t), L = grip distance.
#pragma once

#include <cstddef>

#include "lattice_material.hpp"

namespace bridge {

struct FiniteSpecimenModulus {
  int nx = 0, ny = 0;
  std::size_t particles = 0;
  double strain = 0;      // applied eps [-]
  double E_eff = 0;       // from the grip reaction [Pa]
  double E_energy = 0;    // from pm::bond_energy of the deformed specimen [Pa]
  double U_linear = 0;    // (1/2) u^T K u [J]
  double U_pm = 0;        // pm::bond_energy [J]
  double E_cauchy_born = 0; // the infinite-lattice value [Pa]
};

FiniteSpecimenModulus finite_specimen_modulus(const LatticeMaterial& m, int nx, int ny,
                                              double strain = 1e-5);

} // namespace bridge
