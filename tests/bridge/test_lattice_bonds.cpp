// The bridge's site geometry is the lattice pm builds.
#include <gtest/gtest.h>

#include <algorithm>

#include "bridge/lattice_bonds.hpp"
#include "bridge_test_support.hpp"
#include "pm/shapes.hpp"

namespace {

void expect_matches_pm(pm::LatticeKind kind) {
  const int dim = pm::lattice_dim(kind);
  const double L = 8 * bt::r0;
  auto box = pm::make_box(dim, {0, 0, 0}, {L, L, dim == 3 ? L : 0.0});
  const pm::LatticeSites s = pm::generate_lattice(kind, bt::r0, *box);
  const bridge::SiteGeometry g = bridge::site_geometry(kind, bt::r0);
  EXPECT_EQ(int(g.bonds.size()), s.stride);
  EXPECT_DOUBLE_EQ(g.site_measure, pm::site_measure(kind, bt::r0));
  // Find a site with all bonds and compare its bond vectors (as a set) with the geometry's.
  for (std::size_t i = 0; i < s.size(); ++i) {
    int full = 0;
    for (int k = 0; k < s.stride; ++k)
      full += s.shell[i * s.stride + k] != 0;
    if (full != s.stride)
      continue;
    for (int k = 0; k < s.stride; ++k) {
      const std::size_t at = i * s.stride + k;
      const pm::Vec3 d = s.position[s.neighbour[at]] - s.position[i];
      const Eigen::Vector3d R(d[0], d[1], d[2]);
      const auto it = std::find_if(g.bonds.begin(), g.bonds.end(), [&](const bridge::SiteBond& b) {
        return (b.R - R).norm() < 1e-12 && b.shell == s.shell[at] - 1;
      });
      EXPECT_NE(it, g.bonds.end()) << "pm bond " << R.transpose() << " not in the bridge geometry";
    }
    return;
  }
  FAIL() << "no fully bonded site";
}

TEST(SiteGeometry, MatchesPmLattices) {
  expect_matches_pm(pm::LatticeKind::Hex2D);
  expect_matches_pm(pm::LatticeKind::Bcc3D);
  expect_matches_pm(pm::LatticeKind::Bcc3DNearest);
}

TEST(SiteGeometry, PrimitiveCellHasSiteMeasure) {
  const auto h = bridge::site_geometry(pm::LatticeKind::Hex2D, bt::r0);
  EXPECT_NEAR(std::abs(h.primitive.determinant()), h.site_measure, 1e-18);
  const auto b = bridge::site_geometry(pm::LatticeKind::Bcc3D, bt::r0);
  EXPECT_NEAR(std::abs(b.primitive.determinant()) / b.site_measure, 1.0, 1e-12);
}

} // namespace
