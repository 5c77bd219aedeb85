// Tensile strength of the ideal lattice by the Cauchy-Born (homogeneous deformation)
// estimate. Uniaxial stress along a unit direction n: in the frame whose first axis is n,
// the Green strain component E_nn is the load parameter and every other component is solved
// (Newton, with the analytic tangent of cauchy_born) so that the second Piola-Kirchhoff stress
// has S_nn as its only non-zero component; the Cauchy stress is then uniaxial along the
// deformed fibre. The load is raised until the first bond reaches its critical length
//   r_c = min(break length, r_m),
// i.e. its break length (critical-stretch rule) or the peak of its force curve, whichever
// comes first (beyond r_m the bond softens and the homogeneous state is unstable). The
// strength is the nominal stress there (force per undeformed area, S_nn * lambda with the
// fibre stretch lambda = sqrt(1 + 2 E_nn)); the true (Cauchy) stress is reported beside it.
// The lattice's tensile strength is the smallest over the reported directions.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lattice_material.hpp"

namespace bridge {

struct DirectionalStrength {
  std::string label;
  Eigen::Vector3d direction;
  double stress = 0;         // nominal stress at the event [Pa]
  double true_stress = 0;    // Cauchy stress at the event [Pa]
  double strain = 0;         // engineering strain along n: lambda - 1 [-]
  double lateral_strain = 0; // engineering strain along the first transverse axis [-]
  int limiting_shell = 0;
  bool limited_by_peak = true; // true: a bond reached r_m; false: its break length
  double bond_stretch = 0;     // r / r_rest - 1 of the limiting bond [-]
};

struct StrengthEstimate {
  std::vector<DirectionalStrength>
      directions;              // hex2d: x (along a row), y; bcc3d: [100], [110], [111]
  double tensile_strength = 0; // the smallest of them [Pa]
  std::size_t weakest = 0;     // its index
};

DirectionalStrength uniaxial_strength(const LatticeMaterial& m, const Eigen::Vector3d& n,
                                      const std::string& label);
StrengthEstimate tensile_strength(const LatticeMaterial& m);

} // namespace bridge
