// Multi-phase materials: the constants of each bond type (phase pair) read as a homogeneous
// lattice of that type, and Voigt / Reuss bounds of a phase mixture by volume fraction.
//   Voigt (uniform strain):  C_V = sum_a f_a C_a
//   Reuss (uniform stress):  C_R = (sum_a f_a C_a^-1)^-1
// on the full (Voigt-form) stiffness tensors, so aligned cubic phases are bounded correctly
// too; the bounds' engineering constants use the same readings as the single phase.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "forward_report.hpp"
#include "lattice_material.hpp"

namespace bridge {

struct MultiPhaseMaterial {
  pm::LatticeKind lattice = pm::LatticeKind::Hex2D;
  double r0 = 0;        // [m]
  double thickness = 0; // [m] (2-D)
  std::vector<pm::PhaseSpec> phases;
  std::vector<pm::BondTypeSpec> bond_types; // one per phase pair used
};

struct BondTypeConstants {
  std::string name, phase_a, phase_b;
  bool interface = false; // phase_a != phase_b
  ForwardReport report;   // as a homogeneous lattice of this bond type; density = mean of the
                          // two phases' densities (an interface bond's own "material")
};

// Each bond type as its own lattice material.
LatticeMaterial bond_type_material(const MultiPhaseMaterial& mp, const pm::BondTypeSpec& b);
std::vector<BondTypeConstants> bond_type_constants(const MultiPhaseMaterial& mp);

struct MixtureBounds {
  Eigen::MatrixXd voigt, reuss;      // [Pa]
  double density = 0;                // sum f rho [kg/m^3]
  double E_voigt = 0, E_reuss = 0;   // along x (plane stress in 2-D) [Pa]
  double nu_voigt = 0, nu_reuss = 0; // nu_xy [-]
};

MixtureBounds voigt_reuss(const std::vector<Eigen::MatrixXd>& C,
                          const std::vector<double>& fraction, const std::vector<double>& density);
// Bounds of the phases (each with its own phase-phase bond type) at the given volume fractions,
// in the order of mp.phases; fractions must be non-negative and sum to 1.
MixtureBounds phase_mixture_bounds(const MultiPhaseMaterial& mp,
                                   const std::vector<double>& fraction);

} // namespace bridge
