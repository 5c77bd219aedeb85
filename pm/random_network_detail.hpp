// The stages of generate_random_network (random_network.hpp), exposed for tests and benches:
// sites, Hilbert order, Delaunay edges, clipped Voronoi cells with their per-cell faces.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "random_network.hpp"
#include "shapes.hpp"

namespace pm::detail {

// Site count of rule 1 from the region's measure [m^2 or m^3].
std::size_t target_site_count(int dim, double r0, double region_measure);

// Rule 2: exactly `count` Poisson-disc sites in region (placement order), or
// std::invalid_argument if 2^22 consecutive darts are rejected.
std::vector<Vec3> poisson_disc_sites(const RandomNetworkSpec& spec, const Region& region,
                                     std::size_t count);

// Rule 3: the permutation that sorts p along a Hilbert curve on a grid of cell `cell` [m]
// anchored at lo (stable: ties keep their order).
std::vector<std::uint32_t> hilbert_order(const std::vector<Vec3>& p, int dim, const Vec3& lo,
                                         double cell);

// Delaunay edges, i < j, sorted by (i, j).
struct EdgeList {
  std::vector<std::uint32_t> i, j;
};
// The pairs (min, max) of `edges` sorted, as an EdgeList (both Delaunay functions end here).
EdgeList sorted_edge_list(std::vector<std::pair<std::uint32_t, std::uint32_t>> edges);
EdgeList delaunay_edges_2d(const std::vector<Vec3>& p);
EdgeList delaunay_edges_3d(const std::vector<Vec3>& p);

// Clipped Voronoi cells (rule 4). Faces in CSR: cell c's faces are [face_offset[c],
// face_offset[c + 1]); only faces shared with another site are listed (not the region's
// boundary or the container's walls), each with its clipped measure, in the cell's own order.
struct VoronoiCells {
  std::vector<double> measure;
  std::vector<std::uint8_t> clipped;
  std::vector<std::size_t> face_offset;
  std::vector<std::uint32_t> face_neighbour;
  std::vector<double> face_measure;
};
// 2-D: the neighbours of each site are the Delaunay edges; outline is pm::outline(region).
VoronoiCells voronoi_cells_2d(const std::vector<Vec3>& p, const EdgeList& delaunay,
                              const Outline2D& outline, const Bounds& bounds);
// 3-D: voro++ over region.bounds(); r0 sets the tolerances and the container's blocks.
VoronoiCells voronoi_cells_3d(const std::vector<Vec3>& p, const Region& region, double r0);

// The 3-D measure estimate of rule 1 (midpoint rule, grid r0/4; the box volume if every
// sample is inside).
double estimated_volume(const Region& region, double r0);

} // namespace pm::detail
