// Fracture energy of a straight crack that cuts every bond crossing a lattice plane with unit
// normal m (2-D: a line). For a Bravais lattice the bonds of rest vector R crossing the plane
// number |R . m| / site_measure per unit area (per unit length in 2-D), so
//   bond density  = (1/2) sum_b |R_b . m| / site_measure   (both directions of a bond summed)
//   Gamma         = (1/2) sum_b |R_b . m| dU_b / V          [J/m^2 of crack area]
// with dU_b = U(r_break) - U(r_rest) the energy to separate one bond to its break length and
// V the volume per site (2-D: area times thickness t, i.e. (bonds per length) dU / t).
// Assumes the crack opens bond by bond with no other bond storing energy (no elastic
// unloading, no kinetic losses): a lower-bound-type lattice surface energy.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lattice_material.hpp"

namespace bridge {

struct FractureEnergy {
  std::string label;
  Eigen::Vector3d normal;
  double bond_density = 0; // bonds cut per unit crack length (2-D) [1/m] or area (3-D) [1/m^2]
  double energy = 0;       // Gamma [J/m^2]
};

FractureEnergy fracture_energy(const LatticeMaterial& m, const Eigen::Vector3d& normal,
                               const std::string& label);
// hex2d: crack along a row (normal y) and across the rows (normal x);
// bcc3d: {100} and {110} planes.
std::vector<FractureEnergy> fracture_energies(const LatticeMaterial& m);

} // namespace bridge
