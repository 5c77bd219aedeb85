// The bond vectors of one lattice site (both directions of every bond), by shell: the
// geometry every lattice sum in the bridge runs over. Matches pm::generate_lattice.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "pm/lattice.hpp"

namespace bridge {

struct SiteBond {
  Eigen::Vector3d R; // bond vector at rest [m] (z = 0 in 2-D)
  int shell = 0;     // 0: nearest, 1: next-nearest (BCC)
};

struct SiteGeometry {
  pm::LatticeKind kind = pm::LatticeKind::Hex2D;
  int dim = 2;
  double r0 = 0;               // nearest spacing [m]
  double site_measure = 0;     // area [m^2] (2-D) or volume [m^3] (3-D) per site
  std::vector<SiteBond> bonds; // hex: 6; bcc3d_nearest: 8; bcc3d: 8 + 6
  Eigen::Matrix3d primitive;   // columns: primitive translation vectors (2-D: third = e_z) [m]
};

// hex2d: r0 (cos k pi/3, sin k pi/3), k = 0..5, area per site (sqrt(3)/2) r0^2.
// bcc3d: a/2 (+-1, +-1, +-1) at r0 = sqrt(3) a / 2, and a (+-1,0,0), ... at a = 2 r0/sqrt(3);
//        volume per site a^3 / 2.
SiteGeometry site_geometry(pm::LatticeKind kind, double r0);

} // namespace bridge
