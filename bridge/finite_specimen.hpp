// Effective Young's modulus of a finite hex2d specimen, computed with pm's own model builder
// and force laws. A rectangular specimen of nx sites per row and ny rows is built by
// pm::build_model; the linearised bond network (stiffness k_b = -F'(r_rest) of each pm bond
// class along its rest direction n_b, i.e. K_b = k_b n_b n_b^T) is assembled and solved for a
// static uniaxial-stress test along `axis`:
//   axis 0 (x, along the rows):  grips = first and last particle of every row;
//   axis 1 (y, across the rows): grips = the bottom and the top row.
// Grip particles get the axial displacement u_a = eps x_a of a homogeneous strain eps, one
// grip particle is held in the other direction (rigid-body mode), all other displacements -
// including the grips' lateral ones - relax freely (sparse Cholesky). Then
//   E_eff = F / (B t eps),   F: axial reaction on the far grip,
// with the nominal breadth B the sites represent: ny h (axis x, h = sqrt(3)/2 r0) or nx r0
// (axis y). As a check, the deformed positions are handed to pm::bond_energy:
//   E_energy = 2 U / (eps^2 L B t),  L = grip distance.
// Along x the affine state (with nu = 1/3 contraction) is an exact equilibrium of any such
// strip - the diagonal bonds carry no load - so E_eff = E for every size; along y the free
// zig-zag side edges relax and E_eff approaches the Cauchy-Born E from below as ~ 1 - c/nx.
#pragma once

#include <cstddef>

#include "lattice_material.hpp"

namespace bridge {

struct FiniteSpecimenModulus {
  int nx = 0, ny = 0, axis = 0;
  std::size_t particles = 0;
  double strain = 0;        // applied eps [-]
  double E_eff = 0;         // from the grip reaction [Pa]
  double E_energy = 0;      // from pm::bond_energy of the deformed specimen [Pa]
  double U_linear = 0;      // (1/2) u^T K u [J]
  double U_pm = 0;          // pm::bond_energy [J]
  double E_cauchy_born = 0; // the infinite-lattice value [Pa]
};

FiniteSpecimenModulus finite_specimen_modulus(const LatticeMaterial& m, int nx, int ny,
                                              int axis = 1, double strain = 1e-5);

} // namespace bridge
