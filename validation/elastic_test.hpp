// The virtual uniaxial test of a lattice material: a rectangular hex2d plate or a BCC box,
// gripped at its two ends along `axis` (bottom and top rows, left and right ends, or the two
// end layers of a box), stretched (strain > 0) or compressed (strain < 0) by prescribing the
// axial displacement u_a = eps (X_a - c_a) on the grips (lateral components free), solved to
// static equilibrium with the real bond laws (static_equilibrium.hpp). Measured:
//   E_eff  = F / (A eps),   F: axial grip reaction (mean of the two grips) [N],
//            A: nominal cross-section, the product of the nominal lateral extents (2-D: times
//            the plate thickness). A nominal extent is the particles' extent plus one layer
//            spacing s (hex: s_x = r0/2, s_y = sqrt(3)/2 r0; bcc: a/2), i.e. the breadth the
//            sites represent (hex across the rows: A = nx r0 t);
//   nu_eff = -eps_lat / eps, eps_lat: least-squares slope of u_lat over X_lat of the
//            particles in the middle region |X_a - c_a| <= L/4 (L: grip distance), averaged
//            over the lateral directions;
//   E_energy = 2 U / (eps^2 L A): the bond energy of the solution, a cross-check.
// Grips: one row (hex, axis y), the first / last particle of each row (hex, axis x), the two
// end layers (bcc: both sublattices). The grips are added to the built model as groups "grip_lo"
// and "grip_hi".
#pragma once

#include <array>
#include <string>
#include <vector>

#include "bridge/lattice_material.hpp"
#include "pm/model_builder.hpp"
#include "validation/static_equilibrium.hpp"

namespace validation {

struct ElasticSpecimen {
  bridge::LatticeMaterial material;
  double width_r0 = 40;  // nominal extent along x [r0]
  double height_r0 = 40; // along y [r0]
  double depth_r0 = 0;   // along z (bcc) [r0]; 0: = width_r0
  int axis = 1;          // loading axis: 0 x, 1 y, 2 z (bcc)
  double strain = 1e-4;  // nominal axial strain eps (> 0 tension, < 0 compression)
};

struct ElasticTestResult {
  ElasticSpecimen spec;
  int dim = 2;
  std::size_t particles = 0;
  std::array<int, 3> layers{};      // sites per row / rows (hex), layers per axis (bcc)
  std::array<double, 3> lo{}, hi{}; // particle extents [m]
  std::array<double, 3> nominal{};  // nominal extents [m]
  double grip_length = 0;           // L: mean axial position of the far grip minus the near one [m]
  double area = 0;                  // A [m^2]
  double F_lo = 0, F_hi = 0, F = 0; // axial grip reactions (> 0 in tension) [N]
  double E_eff = 0, nu_eff = 0, E_energy = 0;
  std::array<double, 3> nu_lateral{}; // per lateral direction (0 for the axis)
  double E_bridge = 0, nu_bridge = 0; // Cauchy-Born (plane stress for hex2d)
  std::vector<double> X;              // reference positions, dof dim * i + c [m]
  std::vector<std::uint8_t> grip;     // per particle: 0 none, 1 grip_lo, 2 grip_hi
  StaticResult solve;
  pm::BuiltModel built;
};

// Throws std::invalid_argument (bad specimen), pm::ModelError, pm::InstabilityError.
ElasticTestResult run_elastic_test(const ElasticSpecimen& spec, const StaticOptions& options = {});

// Layer spacing of the lattice along an axis [m] (hex: r0/2 along x, sqrt(3)/2 r0 along y;
// bcc: a/2).
double layer_spacing(pm::LatticeKind kind, double r0, int axis);

} // namespace validation
