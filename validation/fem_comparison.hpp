// The virtual elastic test's specimen and loading solved as a linear-elastic continuum
// (deal.II, fem_reference): the box spanning the grips along the axis and the nominal
// lateral extents across it (the breadth the sites represent, elastic_test.hpp), the grip
// faces given u_a = eps (X_a - c_a) with the lateral components free, the bridge's constants
// of the material (hex2d: isotropic plane stress, E = 2k/(sqrt(3) t), nu = 1/3, the reading
// pm's 2-D runs stand for; bcc: cubic C11, C12, C44). Then
//   E_fit = E_in F_pm / F_fem  (linear: the continuum modulus that reproduces the PM reaction)
// and the PM displacement against the FEM displacement at the particles' reference
// positions, d_i = u_pm,i - u_fem,i after removing by least squares the rigid motion the
// loading leaves free (lateral translation; in 3-D also the rotation about the axis):
//   L2  = sqrt(sum |d_i|^2 / sum |u_fem,i|^2),   max = max |d_i| / max |u_fem,i|,
// over all particles and over the interior (farther than boundary_layer from every face).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "validation/elastic_test.hpp"

namespace validation {

struct FemOptions {
  double cells_per_r0 = 0.5; // element density (the homogeneous answer is exact for Q1)
  unsigned degree = 1;
  int max_cells_per_axis = 80;
};

struct DisplacementError {
  double l2 = 0, max = 0; // relative, see above
  std::size_t points = 0;
};

struct FemComparison {
  std::string material;        // "isotropic plane stress E = ... nu = ..." or "cubic ..."
  double E_in = 0, nu_in = 0;  // continuum constants used (bcc: E100, nu100 of the cubic C)
  double F_fem = 0, E_fit = 0; // [N], [Pa]
  double boundary_layer = 0;   // [m]
  DisplacementError all, interior;
  std::vector<std::array<double, 3>> u_fem; // at each particle [m]
  std::vector<std::array<double, 3>> u_pm;  // the PM displacement with the free rigid motion
                                            // matched to the FEM (least squares) [m]
  std::size_t cells = 0, dofs = 0;
  std::string solver;
  double wall_s = 0;
};

// Throws pm::ModelError (mesh, points), std::invalid_argument.
FemComparison compare_with_fem(const ElasticTestResult& test, double boundary_layer,
                               const FemOptions& options = {});

} // namespace validation
