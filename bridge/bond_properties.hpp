// Properties of one bond class: stiffness, peak-force distance and force, well depth, break
// length and the energy a bond carries off when it breaks. All from pm::PowerLaw.
#pragma once

#include "lattice_material.hpp"

namespace bridge {

struct BondProperties {
  int p = 0, q = 0;
  double G = 0;             // [N m^p]
  double H = 0;             // [N m^q], H = G r_rest^(q-p)
  double rest_length = 0;   // [m]
  double k = 0;             // stiffness at rest -F'(r_rest) = (q-p) G / r^(p+1) [N/m]
  double peak_distance = 0; // r_m = r_rest (q/p)^(1/(q-p)) [m]
  double peak_strain = 0;   // r_m / r_rest - 1 [-]
  double peak_force = 0;    // F_max = (G / r_m^p)(q-p)/q [N]
  double well_depth = 0;    // U(inf) - U(r_rest) = G (q-p) / ((p-1)(q-1) r^(p-1)) [J]
  double break_length = 0;  // [m] (pm's break rule)
  double break_stretch = 0; // break_length / r_rest - 1 [-]
  double break_energy = 0;  // U(break_length) - U(r_rest) [J]: the energy to separate one bond
  double compression_stiffening = 0; // k(0.9 r_rest) / k [-]
};

BondProperties bond_properties(const ShellLaw& s);

} // namespace bridge
