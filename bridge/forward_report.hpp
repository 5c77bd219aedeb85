// The forward bridge in one call: every continuum quantity of a lattice material, a readable
// table, and the TOML [[bond]] fragment a pm case file takes.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "bond_properties.hpp"
#include "elastic_constants.hpp"
#include "fracture_energy.hpp"
#include "lattice_material.hpp"
#include "stable_step.hpp"
#include "strength.hpp"
#include "wave_speeds.hpp"

namespace bridge {

struct ForwardReport {
  LatticeMaterial material;
  std::vector<BondProperties> shells;
  Eigen::MatrixXd C;                        // Voigt stiffness [Pa] (2-D: 3-D reading, C_2D / t)
  std::optional<PlateConstants> plate;      // hex2d
  std::optional<CubicConstants> cubic;      // bcc3d, bcc3d_nearest
  std::vector<WaveSpeeds> waves;            // hex2d: x, y; bcc: [100], [110], [111]
  std::optional<StrengthEstimate> strength; // absent for an unstable lattice
  std::vector<FractureEnergy> fracture;
  StableStepEstimate step;
  std::vector<std::string> notes; // warnings and explanations
};

// max_compression and safety feed the stable step (see stable_step.hpp).
ForwardReport forward_report(const LatticeMaterial& m, double max_compression = 0.1,
                             double safety = 0.5);

// The lattice's headline constants: hex2d: plane-stress E and nu = 1/3; bcc: E and nu along
// [100] (the cube axes are the specimen axes in pm). Throws for an unstable lattice.
double young_modulus(const LatticeMaterial& m);
double poisson_ratio(const LatticeMaterial& m);

void print_forward_report(const ForwardReport& r, std::ostream& out);
// [[bond]] fragment; k and critical_stretch printed with 12 significant digits.
void write_bond_toml(const LatticeMaterial& m, std::ostream& out);

} // namespace bridge
