// The geometry of random (disordered) bond networks (issue 16): sites, bonds, Voronoi cells and
// facets of a statistically isotropic network filling a Region. Self-contained: it builds the
// geometry only; bond laws, stiffness and mass are the model builder's business.
//
// Units: positions, lengths [m]; cell measures [m^2] (2-D) or [m^3] (3-D); facet measures [m]
// (2-D) or [m^2] (3-D). Spec lengths are fractions of the nominal spacing r0.
//
// Rules (doc/model.md, "Random networks: geometry"):
//
// 1. Site count. N = round(|R| / v0), the regular lattice's count at spacing r0:
//      hex2d  v0 = (sqrt(3)/2) r0^2       bcc3d  v0 = 4 r0^3 / (3 sqrt(3)).
//    |R| is the area of the region's outline (2-D) or, in 3-D, the volume estimated by the
//    midpoint rule on a grid of spacing r0/4 over the bounding box (exact for a box).
// 2. Sites. Poisson-disc dart throwing (random sequential addition): a dart is uniform in the
//    bounding box, u = (x >> 11) * 2^-53 from std::mt19937_64(seed) (one u per axis, so the
//    stream is the same on every machine); it is kept if region.contains(p, 0) and no kept
//    site lies closer than d = min_distance * r0 (background grid of cell d / sqrt(dim), at
//    most one site per cell). Darts are thrown until N sites are kept; 2^22 consecutive
//    rejections end it with std::invalid_argument (RSA jams at a coverage of about 0.547 in
//    2-D and 0.38 in 3-D; the default d = 0.7 r0 reaches 0.444 and 0.233). 2-D sites have
//    z = 0. The same spec and region give bitwise the same network.
// 3. Order. Sites are sorted along a Hilbert curve on a grid of cell r0 anchored at the
//    bounding box's low corner (ties: the order they were placed), then numbered.
// 4. Cells. 2-D: the site's Voronoi polygon (the large bounding box clipped by the bisector
//    half-planes of its Delaunay neighbours) intersected with pm::outline(region)
//    (Boost.Geometry) when its bounding box meets an outline segment (then it is "clipped").
//    Curved boundaries are the outline's inscribed polygon (chord error
//    outline_chord_error = 1e-4 of the radius), so the cells tile the outline, not the curve.
//    3-D: voro++ cells in a non-periodic container over the bounding box (they tile the box
//    exactly). A cell is cut if one of its vertices (tolerance 1e-9 r0) or one of the 4x4x4
//    midpoints of its bounding box that lie in the cell is outside the region; its measure is
//    then V_cell * (samples in cell and region) / (samples in cell) over the first 4096
//    points of the R3 Kronecker sequence frac(1/2 + k alpha) on its bounding box (a grid would
//    line up with flat boundaries), and each face's measure is the sum over its fan triangles
//    of A_tri * (share of 64 R2 Kronecker points in the region), the fan and the points taken
//    the same way from both cells. The region's volume comes out within 1e-3 (measured: 1e-4,
//    3.5e-4 and 2e-5 for a sphere of radius 8 r0, a cylinder and a box with a spherical void;
//    doc/model.md). Cut cells and cells on the container's walls (exact) are "clipped".
//    Region features smaller than a quarter of a cell (a void inside one cell) may be missed
//    by the cut test.
// 5. Bonds. Delaunay edges (CGAL, Exact_predicates_inexact_constructions_kernel) kept iff
//      |x_j - x_i| <= max_bond_length * r0,
//      region.contains(x_i + (k/8)(x_j - x_i), 0) for k = 1..7 (the midpoint and six more
//        points: no bond across a hole, a notch or a slit wider than 1/8 of the bond), and
//      facet_ij >= min_facet * r0^(dim-1) and facet_ij > 0   (slivers dropped),
//    facet_ij = the mean of the shared Voronoi facet as seen from cell i and from cell j,
//    clipped to the region. Listed with bond_i < bond_j, sorted by (i, j).
// 6. Measures. region_measure = area of the outline (2-D; sum of cell_measure to round-off)
//    or the sum of cell_measure (3-D). For a cell that is not clipped and keeps all its
//    Delaunay edges, sum_j facet_ij (x_j - x_i) / |x_j - x_i| = 0 (the divergence theorem on
//    the cell): uniform dilation is then an exact equilibrium of k_ij ~ facet_ij / length_ij.
#pragma once

#include <cstdint>
#include <vector>

#include "region.hpp"
#include "vec.hpp"

namespace pm {

struct RandomNetworkSpec {
  int dim = 2;               // 2 or 3
  double r0 = 0;             // nominal spacing [m]; sets the site count (rule 1)
  double min_distance = 0.7; // Poisson-disc minimum site distance [r0]
  // Defaults keep every Delaunay edge that crosses a facet inside the region, so that every
  // closed cell keeps its closure (rule 6, the Voronoi rule's patch test) to round-off: a
  // dropped interior facet leaves its cell out of balance under dilation (measured: 1.3 % of
  // a bond force at min_facet 0.02 and max_bond_length 2, where 10 % of the 3-D edges are
  // slivers and some interior 3-D edges exceed 2 r0). Raise min_facet to trade that closure
  // for fewer (near-zero stiffness) bonds.
  double max_bond_length = 3.0; // longer Delaunay edges are not bonds [r0]
  double min_facet = 0.0;       // smaller clipped facets are not bonds [r0 (2-D), r0^2 (3-D)]
  std::uint64_t seed = 0;
};

struct RandomNetwork {
  int dim = 2;
  std::vector<Vec3> position;                // [m], along a Hilbert curve (rule 3)
  std::vector<double> cell_measure;          // clipped Voronoi cell [m^2] or [m^3]
  std::vector<std::uint8_t> cell_clipped;    // 1 if the cell is cut by the region boundary
  std::vector<std::uint32_t> bond_i, bond_j; // one entry per bond, bond_i < bond_j, sorted
  std::vector<double> bond_length;           // initial length [m]
  std::vector<double> facet_measure;         // clipped Voronoi facet [m] or [m^2]
  double region_measure = 0;                 // what the cells tile (rule 6)
  std::size_t size() const { return position.size(); }
  int max_degree() const;
};

// Throws std::invalid_argument with a clear message: a bad spec, a region of another
// dimension, a 2-D region without an outline, or N sites not reachable at this min_distance.
RandomNetwork generate_random_network(const RandomNetworkSpec& spec, const Region& region);

} // namespace pm
