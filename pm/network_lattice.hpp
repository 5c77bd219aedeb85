// A random network (random_network.hpp) in the form the model builder cuts and bonds:
// LatticeSites with the network's largest bond count as the slot stride (one shell), plus
// each bond's rest-length scale and Voronoi stiffness weight per site slot and each site's
// mass scale. Sites are numbered in the network's Hilbert order, and inside each slot block
// of kSlotBlock = 256 sites by bond count, largest first (stable): the bond kernel's
// 8-particle chunks then hold nearly equal counts and skip their empty rows.
//
// Stiffness rule (doc/model.md, "Random networks"): bond b between sites i and j, of length
// L_b, crossing the Voronoi facet of measure A_b (2-D: a length [m], 3-D: an area [m^2]),
// gets the stiffness at rest
//   k_b = w_b k,   w_b = (A_b / L_b) / (A_ref / L_ref),
// k the bond type's k and A_ref / L_ref the regular lattice's nearest bond (hex2d: facet
// r0 / sqrt(3) over r0, so 1 / sqrt(3); bcc3d: hexagonal facet sqrt(3) r0^2 / 4 over r0, so
// sqrt(3) r0 / 4 [m]), so a regular lattice read as a network has w = 1. Why this rule: the
// force on site i under a uniform dilation r = (1 + e) L of every bond is
//   f_i = sum_j w_ij s_ij F_c((1 + e) r0) n_ij  with  w s = A / (r0 A_ref / L_ref),
// i.e. F_c((1 + e) r0) / (r0 A_ref / L_ref) * sum_j A_ij n_ij = 0 for every cell closed by its
// facets (the divergence theorem on a convex polygon or polyhedron): uniform dilation is an
// exact equilibrium at any amplitude, the patch test of the bulk mode. A uniform k fails it
// (sum_j L_ij n_ij != 0). Deviatoric strains relax non-affinely (the affine estimate of
// bridge/network_elasticity.hpp is an upper bound). The peak force w s F_peak is then
// proportional to the facet: a bond fails at one stress, F / A.
//
// Rest length: each bond's initial length, s_b = L_b / r0, so the network starts stress-free.
// Mass: m_i = rho V_i with V_i the Voronoi cell clipped to the specimen (times the plate
// thickness in 2-D), as a scale of the nominal site measure: mass_scale_i = V_i / site_measure.
#pragma once

#include <vector>

#include "lattice.hpp"
#include "model_builder.hpp"

namespace pm {

struct NetworkLattice {
  LatticeSites sites;             // shell 1 (index 0) for every bond; the site itself where empty
  std::vector<double> rest_scale; // per site slot (i * stride + k): L_b / r0
  std::vector<double> weight;     // per site slot: w_b
  std::vector<double> mass_scale; // per site: V_i / site_measure(kind, r0)
  double region_measure = 0;      // the specimen's measure the cells tile [m^2] or [m^3]
};

// A_ref / L_ref of the rule above: 1 / sqrt(3) in 2-D, sqrt(3) r0 / 4 [m] in 3-D.
double voronoi_reference_ratio(int dim, double r0);

// The network of a random2d / random3d specimen: sites in the shape minus its voids.
// Throws ModelError (subject "lattice") if the network cannot be made.
NetworkLattice make_network_lattice(const SpecimenSpec& sp);

} // namespace pm
