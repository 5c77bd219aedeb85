// Lattice generation: neighbour counts, bond lengths, symmetry of the slot table.
#include <gtest/gtest.h>

#include <cmath>

#include "pm/force_law.hpp"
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

// ---- Rotated lattices ([lattice] rotation) -------------------------------------------------

// A site is "interior" if it keeps every bond its lattice gives it.
bool full_row(const pm::LatticeSites& s, std::size_t i) {
  for (int k = 0; k < s.stride; ++k)
    if (s.shell[i * s.stride + k] == 0)
      return false;
  return true;
}

TEST(LatticeRotation, BondsKeepTheirLengthsAndTurnWithTheLattice) {
  const double deg = 17.0, th = deg * M_PI / 180.0;
  auto box = pm::make_box(2, {0, 0, 0}, {30 * r0, 20 * r0, 0});
  const auto s = pm::generate_lattice(pm::LatticeKind::Hex2D, r0, *box, deg);
  expect_symmetric_bonds(s, pm::LatticeKind::Hex2D);
  // Every bond direction is one of the lattice's turned by the angle: angle - deg = 0 mod 60.
  std::size_t interior = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (int k = 0; k < 6; ++k)
      if (s.shell[i * 6 + k]) {
        const auto d = s.position[s.neighbour[i * 6 + k]] - s.position[i];
        const double a = std::atan2(d[1], d[0]) - th;
        EXPECT_NEAR(std::remainder(a, M_PI / 3.0), 0.0, 1e-9);
      }
    const auto& x = s.position[i];
    if (x[0] > 1.5 * r0 && x[0] < 28.5 * r0 && x[1] > 1.5 * r0 && x[1] < 18.5 * r0) {
      EXPECT_TRUE(full_row(s, i)) << "interior site " << i << " lost a bond";
      ++interior;
    }
  }
  EXPECT_GT(interior, 400u);
  // The anchor (the box's lower corner) is a site.
  double closest = 1e300;
  for (const auto& x : s.position)
    closest = std::min(closest, pm::norm(x));
  EXPECT_LT(closest, 1e-12);
}

TEST(LatticeRotation, SiteCountMatchesAreaAtAnyAngle) {
  // The cut must cover the whole turned domain: no corner of the box left empty.
  const double w = 100 * r0, h = 80 * r0;
  auto box = pm::make_box(2, {0, 0, 0}, {w, h, 0});
  const double expect = w * h / pm::site_measure(pm::LatticeKind::Hex2D, r0);
  for (double deg : {7.0, 30.0, 45.0, 90.0, -123.0}) {
    const auto s = pm::generate_lattice(pm::LatticeKind::Hex2D, r0, *box, deg);
    EXPECT_NEAR(double(s.size()) / expect, 1.0, 0.03) << deg << " degrees";
    // Each quarter of the box holds a quarter of the sites.
    std::size_t q[4] = {0, 0, 0, 0};
    for (const auto& x : s.position)
      ++q[(x[0] > w / 2) + 2 * (x[1] > h / 2)];
    for (std::size_t c : q)
      EXPECT_NEAR(double(c) / (expect / 4), 1.0, 0.05) << deg << " degrees";
  }
  // 60 degrees is a symmetry of the hex lattice, so the count is the unturned one's within
  // the boundary rows.
  const auto s0 = pm::generate_lattice(pm::LatticeKind::Hex2D, r0, *box);
  const auto s60 = pm::generate_lattice(pm::LatticeKind::Hex2D, r0, *box, 60.0);
  EXPECT_NEAR(double(s60.size()), double(s0.size()), 2 * (w + h) / r0);
}

// Strain energy per interior site under the affine strain x -> (I + eps) x, each bond counted
// half: 1/2 sum over its bonds of U(r) - U(r0).
double energy_per_site(const pm::LatticeSites& s, const pm::PowerLaw& law, const double eps[2][2],
                       std::size_t& count) {
  double e = 0;
  count = 0;
  auto strained = [&](const pm::Vec3& x) {
    return pm::Vec3{x[0] + eps[0][0] * x[0] + eps[0][1] * x[1],
                    x[1] + eps[1][0] * x[0] + eps[1][1] * x[1], 0.0};
  };
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!full_row(s, i))
      continue;
    ++count;
    for (int k = 0; k < 6; ++k) {
      const double r =
          pm::norm(strained(s.position[s.neighbour[i * 6 + k]]) - strained(s.position[i]));
      e += 0.5 * (law.potential(r) - law.potential(r0));
    }
  }
  return e / double(count);
}

TEST(LatticeRotation, HexElasticEnergyIsIsotropic) {
  // The triangular lattice with nearest-neighbour springs k is isotropic at small strain:
  // a uniaxial strain e along x stores W = (k r0^2 / 2) e^2 sum_{3 directions} cos^4 = 9/16
  // k r0^2 e^2 per site, whatever the lattice's angle. A shear e_xy = g stores 3/4 k r0^2 g^2
  // (sum 4 cos^2 sin^2 = 3/2 over the 3 directions).
  const double k = 1e5, e = 1e-5;
  const auto law = pm::PowerLaw::from_stiffness(7, 14, k, r0);
  auto disc = pm::make_disc({0.02, 0.02}, 15 * r0);
  const double uni[2][2] = {{e, 0}, {0, 0}};
  const double shear[2][2] = {{0, e}, {e, 0}};
  for (double deg : {0.0, 11.0, 30.0, 47.5}) {
    const auto s = pm::generate_lattice(pm::LatticeKind::Hex2D, r0, *disc, deg);
    std::size_t n = 0;
    const double wu = energy_per_site(s, law, uni, n);
    EXPECT_GT(n, 500u);
    EXPECT_NEAR(wu / (9.0 / 16.0 * k * r0 * r0 * e * e), 1.0, 1e-3) << deg << " degrees";
    const double ws = energy_per_site(s, law, shear, n);
    EXPECT_NEAR(ws / (0.75 * k * r0 * r0 * e * e), 1.0, 1e-3) << deg << " degrees";
  }
}

TEST(LatticeRotation, BccTurnsAboutZ) {
  const double deg = 25.0, th = deg * M_PI / 180.0;
  auto box = pm::make_box(3, {0, 0, 0}, {8 * r0, 8 * r0, 6 * r0});
  const auto s = pm::generate_lattice(pm::LatticeKind::Bcc3D, r0, *box, deg);
  expect_symmetric_bonds(s, pm::LatticeKind::Bcc3D);
  const double expect = 8 * 8 * 6 * r0 * r0 * r0 / pm::site_measure(pm::LatticeKind::Bcc3D, r0);
  EXPECT_NEAR(double(s.size()) / expect, 1.0, 0.15); // small box: boundary layers
  // Next-nearest bonds lie along the turned cube axes: x' = (cos, sin, 0), y', z.
  std::size_t full = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (int k = 8; k < 14; ++k)
      if (s.shell[i * 14 + k]) {
        const auto d = s.position[s.neighbour[i * 14 + k]] - s.position[i];
        const double along_x = std::abs(d[0] * std::cos(th) + d[1] * std::sin(th));
        const double along_y = std::abs(-d[0] * std::sin(th) + d[1] * std::cos(th));
        const double a = pm::norm(d);
        EXPECT_NEAR(std::max({along_x, along_y, std::abs(d[2])}), a, 1e-12);
      }
    full += full_row(s, i);
  }
  EXPECT_GT(full, 50u);
}

} // namespace
