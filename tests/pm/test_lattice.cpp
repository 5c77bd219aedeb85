// Lattice generation: neighbour counts, bond lengths, symmetry of the slot table.
#include <gtest/gtest.h>

#include <cmath>

#include "pm/lattice.hpp"
#include "pm/shapes.hpp"

namespace {

constexpr double r0 = 0.002;

void expect_symmetric_bonds(const pm::LatticeSites& s, pm::LatticeKind kind) {
  for (std::size_t i = 0; i < s.size(); ++i)
    for (int k = 0; k < s.stride; ++k) {
      const std::size_t at = i * s.stride + k;
      if (s.shell[at] == 0) {
        EXPECT_EQ(s.neighbour[at], i);
        continue;
      }
      const std::uint32_t j = s.neighbour[at];
      const double r = pm::norm(s.position[i] - s.position[j]);
      EXPECT_NEAR(r, pm::shell_distance(kind, r0, s.shell[at] - 1), 1e-12);
      int back = 0;
      for (int k2 = 0; k2 < s.stride; ++k2)
        back += s.neighbour[j * s.stride + k2] == i && s.shell[j * s.stride + k2] == s.shell[at];
      EXPECT_EQ(back, 1) << "bond " << i << "-" << j << " is not mirrored";
    }
}

TEST(Lattice, HexInteriorHasSixNeighboursAtR0) {
  auto box = pm::make_box(2, {0, 0, 0}, {20 * r0, 20 * r0, 0});
  const auto s = pm::generate_lattice(pm::LatticeKind::Hex2D, r0, *box);
  ASSERT_GT(s.size(), 400u);
  expect_symmetric_bonds(s, pm::LatticeKind::Hex2D);
  std::size_t six = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    int c = 0;
    for (int k = 0; k < 6; ++k)
      c += s.shell[i * 6 + k] != 0;
    const auto& x = s.position[i];
    const bool interior =
        x[0] > 1.5 * r0 && x[0] < 18.5 * r0 && x[1] > 1.5 * r0 && x[1] < 18.5 * r0;
    if (interior) {
      EXPECT_EQ(c, 6);
    }
    six += c == 6;
  }
  EXPECT_GT(six, 300u);
}

TEST(Lattice, HexSiteCountMatchesArea) {
  const double w = 100 * r0, h = 80 * r0;
  auto box = pm::make_box(2, {0, 0, 0}, {w, h, 0});
  const auto s = pm::generate_lattice(pm::LatticeKind::Hex2D, r0, *box);
  const double expect = w * h / pm::site_measure(pm::LatticeKind::Hex2D, r0);
  EXPECT_NEAR(double(s.size()) / expect, 1.0, 0.03);
}

TEST(Lattice, BccHasEightPlusSixNeighbours) {
  auto box = pm::make_box(3, {0, 0, 0}, {8 * r0, 8 * r0, 8 * r0});
  for (auto kind : {pm::LatticeKind::Bcc3D, pm::LatticeKind::Bcc3DNearest}) {
    const auto s = pm::generate_lattice(kind, r0, *box);
    expect_symmetric_bonds(s, kind);
    const double a = 2 * r0 / std::sqrt(3.0);
    std::size_t full = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      int n1 = 0, n2 = 0;
      for (int k = 0; k < s.stride; ++k) {
        n1 += s.shell[i * s.stride + k] == 1;
        n2 += s.shell[i * s.stride + k] == 2;
      }
      const auto& x = s.position[i];
      bool interior = true;
      for (int d = 0; d < 3; ++d)
        interior = interior && x[d] > 1.1 * a && x[d] < 8 * r0 - 1.1 * a;
      if (interior) {
        EXPECT_EQ(n1, 8);
        EXPECT_EQ(n2, kind == pm::LatticeKind::Bcc3D ? 6 : 0);
        ++full;
      }
    }
    EXPECT_GT(full, 50u);
  }
}

} // namespace
