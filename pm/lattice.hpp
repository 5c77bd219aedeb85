// Lattice generation: sites of a 2-D hexagonal or 3-D BCC lattice inside a region, and their
// bonds, enumerated constructively from the lattice's integer coordinates (no pair search).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "region.hpp"

namespace pm {

enum class LatticeKind {
  Hex2D,        // triangular, 6 nearest neighbours at r0
  Bcc3D,        // 8 nearest at r0 and 6 next-nearest at a = 2 r0 / sqrt(3)
  Bcc3DNearest, // 8 nearest only: mechanically unstable (C11 = C12), for fidelity to the paper
  // Random networks (pm/random_network.hpp): seeded Poisson-disc sites at the density of the
  // regular lattice of the same r0 (hex2d's, bcc3d's), Delaunay bonds, Voronoi masses and
  // stiffnesses. Statistically isotropic; r0 is a nominal spacing. Built by build_model, not
  // by generate_lattice.
  Random2D,
  Random3D,
};

// True for random2d and random3d.
bool is_random_network(LatticeKind k);

LatticeKind lattice_kind_from_string(const std::string& s); // "hex2d", "bcc3d", "bcc3d_nearest"
std::string to_string(LatticeKind k);
int lattice_dim(LatticeKind k);
int lattice_stride(LatticeKind k); // neighbour slots per particle; random networks: throws
                                   // std::invalid_argument (their stride is the network's
                                   // largest bond count)
int lattice_shells(LatticeKind k); // 1 or 2
// Ideal rest length of shell s [m]; random networks: r0 for shell 0 (each bond's own rest
// length is its initial length, BondSlots::rest_scale).
double shell_distance(LatticeKind k, double r0, int s);
// Volume (3-D) or area (2-D) per site [m^3] or [m^2]; random networks: the mean, that of the
// regular lattice of the same r0 (hex2d, bcc3d), which sets their number of sites.
double site_measure(LatticeKind k, double r0);

struct LatticeSites {
  int dim = 2;
  int stride = 0;
  std::vector<Vec3> position;           // [m]
  std::vector<std::uint32_t> neighbour; // size n * stride; the site itself where empty
  std::vector<std::uint8_t> shell;      // size n * stride; 0 = empty, s + 1 = shell s

  std::size_t size() const { return position.size(); }
};

// All sites of the lattice (anchored at the region's lower bound) that lie in the region,
// with their bonds to the other kept sites. Site order is row-major (x fastest), which keeps
// bonded particles close in memory.
//
// rotation_deg != 0 turns the lattice about the z axis through the anchor (the region's
// lower bound corner, which stays a site) by that angle [degrees, counter-clockwise]: the
// sites and bonds are enumerated in the lattice frame over a box that covers the region's
// bounding box turned back by the angle, then each site is turned, then the region cuts.
// Bonds, shells and the row-major order (in the lattice frame) are those of the unturned
// lattice. bcc3d and bcc3d_nearest turn about z as well. 0 is the unturned lattice, bitwise.
LatticeSites generate_lattice(LatticeKind kind, double r0, const Region& region,
                              double rotation_deg = 0.0);

} // namespace pm
