// Random networks' geometry (pm/random_network.hpp): determinism, Poisson-disc spacing, site
// count, cells tiling the region, symmetric facets, bonds that stay in the region, degrees,
// the divergence identity of the Voronoi cells, voro++ against CGAL.
// Suites are lower case so that `ctest -R random_network` selects them.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <set>
#include <stdexcept>
#include <utility>

#include "pm/random_network.hpp"
#include "pm/random_network_detail.hpp"
#include "pm/shapes.hpp"

namespace {

constexpr double pi = std::numbers::pi;
constexpr double r0 = 0.002; // [m]

pm::RandomNetworkSpec spec2(std::uint64_t seed = 1) {
  pm::RandomNetworkSpec s;
  s.dim = 2;
  s.r0 = r0;
  s.seed = seed;
  return s;
}

pm::RandomNetworkSpec spec3(std::uint64_t seed = 1) {
  pm::RandomNetworkSpec s = spec2(seed);
  s.dim = 3;
  return s;
}

// 40 x 30 r0 with a disc hole of radius 6 r0.
pm::RegionPtr plate_with_hole() {
  return pm::make_difference(pm::make_rectangle({0, 0}, {40 * r0, 30 * r0}),
                             pm::make_disc({20 * r0, 15 * r0}, 6 * r0));
}

double sum(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x;
  return s;
}

std::vector<int> degrees(const pm::RandomNetwork& n) {
  std::vector<int> d(n.size(), 0);
  for (std::size_t b = 0; b < n.bond_i.size(); ++b) {
    ++d[n.bond_i[b]];
    ++d[n.bond_j[b]];
  }
  return d;
}

void expect_equal(const pm::RandomNetwork& a, const pm::RandomNetwork& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(a.position == b.position);
  EXPECT_TRUE(a.cell_measure == b.cell_measure);
  EXPECT_TRUE(a.bond_i == b.bond_i);
  EXPECT_TRUE(a.bond_j == b.bond_j);
  EXPECT_TRUE(a.bond_length == b.bond_length);
  EXPECT_TRUE(a.facet_measure == b.facet_measure);
  EXPECT_EQ(a.region_measure, b.region_measure);
}

// Structure shared by every network: sorted unique bonds i < j, lengths, positive measures.
void expect_well_formed(const pm::RandomNetwork& n, const pm::RandomNetworkSpec& s) {
  ASSERT_EQ(n.cell_measure.size(), n.size());
  ASSERT_EQ(n.cell_clipped.size(), n.size());
  ASSERT_EQ(n.bond_j.size(), n.bond_i.size());
  ASSERT_EQ(n.bond_length.size(), n.bond_i.size());
  ASSERT_EQ(n.facet_measure.size(), n.bond_i.size());
  for (std::size_t b = 0; b < n.bond_i.size(); ++b) {
    ASSERT_LT(n.bond_i[b], n.bond_j[b]);
    if (b > 0) {
      ASSERT_TRUE(std::make_pair(n.bond_i[b - 1], n.bond_j[b - 1]) <
                  std::make_pair(n.bond_i[b], n.bond_j[b]));
    }
    EXPECT_EQ(n.bond_length[b], pm::norm(n.position[n.bond_j[b]] - n.position[n.bond_i[b]]));
    EXPECT_LE(n.bond_length[b], s.max_bond_length * s.r0);
    EXPECT_GE(n.bond_length[b], s.min_distance * s.r0);
    EXPECT_GE(n.facet_measure[b], s.min_facet * std::pow(s.r0, s.dim - 1));
  }
  for (double v : n.cell_measure)
    EXPECT_GT(v, 0);
}

TEST(random_network, same_seed_same_network_other_seed_differs) {
  const auto region = plate_with_hole();
  const auto a = pm::generate_random_network(spec2(7), *region);
  const auto b = pm::generate_random_network(spec2(7), *region);
  expect_equal(a, b);
  const auto c = pm::generate_random_network(spec2(8), *region);
  EXPECT_EQ(c.size(), a.size());
  EXPECT_FALSE(c.position == a.position);

  const auto box = pm::make_box(3, {0, 0, 0}, {10 * r0, 8 * r0, 6 * r0});
  const auto d = pm::generate_random_network(spec3(7), *box);
  const auto e = pm::generate_random_network(spec3(7), *box);
  expect_equal(d, e);
  const auto f = pm::generate_random_network(spec3(9), *box);
  EXPECT_FALSE(f.position == d.position);

  // The cells are computed in parallel: one thread gives bitwise the same network.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto a1 = pm::generate_random_network(spec2(7), *region);
  const auto sphere = pm::make_sphere({0, 0, 0}, 6 * r0);
  const auto g1 = pm::generate_random_network(spec3(7), *sphere);
  omp_set_num_threads(std::max(threads, 2));
  const auto g2 = pm::generate_random_network(spec3(7), *sphere);
  omp_set_num_threads(threads);
  expect_equal(a, a1);
  expect_equal(g1, g2);
  // A fingerprint of the sites: the same in every build (release -march=native, portable,
  // asan), as the stream and the arithmetic are fixed; a change here changes every network.
  std::uint64_t h = 1469598103934665603ull;
  for (const pm::Vec3& x : a.position)
    for (int k = 0; k < 2; ++k) {
      std::uint64_t bits;
      std::memcpy(&bits, &x.c[k], sizeof bits);
      h = (h ^ bits) * 1099511628211ull;
    }
  std::printf("2-D sites of seed 7: FNV-1a %016llx\n", static_cast<unsigned long long>(h));
  EXPECT_EQ(h, 0x094ddc1ca5bf1319ull);
}

TEST(random_network, min_distance_and_site_count) {
  for (int dim : {2, 3}) {
    const auto region = dim == 2 ? plate_with_hole() : pm::make_sphere({0, 0, 0}, 7 * r0);
    const auto s = dim == 2 ? spec2(3) : spec3(3);
    const auto n = pm::generate_random_network(s, *region);
    expect_well_formed(n, s);
    // Rule 1: the regular lattice's count on the region's measure.
    const double v0 =
        dim == 2 ? std::sqrt(3.0) / 2 * r0 * r0 : 4 * r0 * r0 * r0 / (3 * std::sqrt(3.0));
    const double analytic =
        dim == 2 ? 40 * 30 * r0 * r0 - pi * 36 * r0 * r0 : 4.0 / 3 * pi * 343 * r0 * r0 * r0;
    const double expected = std::round((dim == 2 ? n.region_measure : analytic) / v0);
    EXPECT_NEAR(static_cast<double>(n.size()), expected, dim == 2 ? 0.0 : 0.01 * expected);
    if (dim == 3) { // exactly the count of the volume estimate
      EXPECT_EQ(n.size(),
                pm::detail::target_site_count(3, r0, pm::detail::estimated_volume(*region, r0)));
    }
    // Every pair (brute force) at least min_distance apart, every site in the region.
    double closest = 1e300;
    for (std::size_t i = 0; i < n.size(); ++i) {
      EXPECT_TRUE(region->contains(n.position[i], 0));
      for (std::size_t j = i + 1; j < n.size(); ++j)
        closest = std::min(closest, pm::norm(n.position[j] - n.position[i]));
    }
    EXPECT_GE(closest, s.min_distance * r0);
    std::printf("%d-D: %zu sites, closest pair %.4f r0\n", dim, n.size(), closest / r0);
  }
}

TEST(random_network, sites_follow_a_hilbert_curve) {
  // Consecutive sites are neighbours on the curve: the mean step is about one grid cell
  // (a random order would give about a third of the plate's size, ~12 r0).
  const auto n = pm::generate_random_network(spec2(), *plate_with_hole());
  double step = 0;
  for (std::size_t s = 1; s < n.size(); ++s)
    step += pm::norm(n.position[s] - n.position[s - 1]);
  step /= static_cast<double>(n.size() - 1);
  EXPECT_LT(step, 1.5 * r0);
}

// Rule 6 on several 2-D shapes: the clipped cells tile the outline to round-off, and the
// outline is the analytic area (exact for polygons, inscribed for discs).
TEST(random_network, cells_tile_the_region_2d) {
  struct Case {
    const char* name;
    pm::RegionPtr region;
    double area;
    double tol; // relative, of the outline against the analytic area
  };
  const double hole = pi * 36 * r0 * r0;
  const std::vector<Case> cases = {
      // An inscribed polygon of sagitta e R misses about (2/3) e (2 pi R) R = (4/3) e pi R^2.
      {"plate with a hole", plate_with_hole(), 1200 * r0 * r0 - hole,
       1.5 * pm::outline_chord_error * hole / (1200 * r0 * r0 - hole)},
      {"L-shaped union",
       pm::make_union({pm::make_rectangle({0, 0}, {30 * r0, 10 * r0}),
                       pm::make_rectangle({0, 0}, {10 * r0, 30 * r0})}),
       500 * r0 * r0, 1e-12},
      {"notched plate (difference)",
       pm::make_difference(pm::make_rectangle({0, 0}, {30 * r0, 20 * r0}),
                           pm::make_polygon({{-r0, 8 * r0}, {12 * r0, 10 * r0}, {-r0, 12 * r0}})),
       600 * r0 * r0 - 0.5 * 12 * (4 * 12.0 / 13) * r0 * r0, 1e-12},
      {"disc", pm::make_disc({0, 0}, 15 * r0), pi * 225 * r0 * r0, 1.5 * pm::outline_chord_error}};
  for (const Case& c : cases) {
    const auto s = spec2(11);
    const auto n = pm::generate_random_network(s, *c.region);
    expect_well_formed(n, s);
    const double cells = sum(n.cell_measure);
    EXPECT_NEAR(cells, n.region_measure, 1e-12 * n.region_measure) << c.name;
    EXPECT_NEAR(n.region_measure, c.area, c.tol * c.area) << c.name;
    std::size_t clipped = 0;
    for (auto f : n.cell_clipped)
      clipped += f;
    std::printf("%-28s %5zu sites (%zu cut), cells - outline = %.2e relative, outline - "
                "analytic = %.2e relative\n",
                c.name, n.size(), clipped, (cells - n.region_measure) / n.region_measure,
                (n.region_measure - c.area) / c.area);
  }
}

TEST(random_network, cells_tile_the_box_3d_and_approximate_curved_regions) {
  const auto box = pm::make_box(3, {0, 0, 0}, {20 * r0, 15 * r0, 10 * r0});
  const auto n = pm::generate_random_network(spec3(5), *box);
  expect_well_formed(n, spec3(5));
  const double v = 3000 * r0 * r0 * r0;
  EXPECT_NEAR(sum(n.cell_measure), v, 1e-12 * v);
  EXPECT_NEAR(n.region_measure, v, 1e-12 * v);
  // A box is voro++'s container: only the cells on its walls touch the boundary.
  for (std::size_t i = 0; i < n.size(); ++i) {
    const pm::Vec3& x = n.position[i];
    const double wall =
        std::min({x[0], x[1], x[2], 20 * r0 - x[0], 15 * r0 - x[1], 10 * r0 - x[2]});
    if (wall > 2.5 * r0) {
      EXPECT_EQ(n.cell_clipped[i], 0);
    }
  }
  std::printf("box: %zu sites, cells - box = %.2e relative\n", n.size(),
              (sum(n.cell_measure) - v) / v);

  struct Case {
    const char* name;
    pm::RegionPtr region;
    double volume;
  };
  const double R = 8 * r0;
  const std::vector<Case> cases = {
      {"sphere", pm::make_sphere({0, 0, 0}, R), 4.0 / 3 * pi * R * R * R},
      {"cylinder", pm::make_cylinder({0, 0, 0}, {1, 1, 0}, 5 * r0, 8 * r0),
       pi * 25 * r0 * r0 * 16 * r0},
      {"box minus a spherical void",
       pm::make_difference(pm::make_box(3, {0, 0, 0}, {16 * r0, 16 * r0, 16 * r0}),
                           pm::make_sphere({8 * r0, 8 * r0, 8 * r0}, 5 * r0)),
       4096 * r0 * r0 * r0 - 4.0 / 3 * pi * 125 * r0 * r0 * r0}};
  for (const Case& c : cases) {
    const auto m = pm::generate_random_network(spec3(5), *c.region);
    expect_well_formed(m, spec3(5));
    EXPECT_NEAR(sum(m.cell_measure), m.region_measure, 1e-12 * m.region_measure);
    const double err = (m.region_measure - c.volume) / c.volume;
    EXPECT_LT(std::abs(err), 1e-3) << c.name;
    std::printf("%-28s %5zu sites: cells - analytic = %.2e relative\n", c.name, m.size(), err);
  }
}

// Every face a cell lists towards another site is listed back by that site with the same
// measure (the mean of the two is the bond's facet).
TEST(random_network, facets_are_shared_symmetrically) {
  for (int dim : {2, 3}) {
    const auto region =
        dim == 2 ? plate_with_hole()
                 : pm::make_difference(pm::make_box(3, {0, 0, 0}, {12 * r0, 12 * r0, 12 * r0}),
                                       pm::make_sphere({6 * r0, 6 * r0, 6 * r0}, 3 * r0));
    const auto s = dim == 2 ? spec2(2) : spec3(2);
    const auto n = pm::generate_random_network(s, *region);
    const auto edges = dim == 2 ? pm::detail::delaunay_edges_2d(n.position)
                                : pm::detail::delaunay_edges_3d(n.position);
    const auto cells = dim == 2 ? pm::detail::voronoi_cells_2d(
                                      n.position, edges, *pm::outline(*region), region->bounds())
                                : pm::detail::voronoi_cells_3d(n.position, *region, r0);
    const double unit = dim == 2 ? r0 : r0 * r0;
    auto face = [&](std::uint32_t c, std::uint32_t other) {
      for (std::size_t f = cells.face_offset[c]; f < cells.face_offset[c + 1]; ++f)
        if (cells.face_neighbour[f] == other)
          return cells.face_measure[f];
      return -1.0;
    };
    std::size_t faces = 0, missing = 0;
    double worst = 0;
    for (std::uint32_t c = 0; c < n.size(); ++c)
      for (std::size_t f = cells.face_offset[c]; f < cells.face_offset[c + 1]; ++f) {
        const double back = face(cells.face_neighbour[f], c);
        ++faces;
        if (back < 0) {
          ++missing; // only a face of round-off size may be seen from one side
          EXPECT_LT(cells.face_measure[f], 1e-9 * unit);
          continue;
        }
        worst = std::max(worst, std::abs(back - cells.face_measure[f]) / unit);
      }
    EXPECT_LT(worst, 1e-9);
    std::printf("%d-D: %zu faces, %zu seen from one side only, worst mismatch %.2e r0^%d\n", dim,
                faces, missing, worst, dim - 1);
  }
}

// A bond never leaves the region: none crosses the hole, none crosses a slit 0.3 r0 wide.
TEST(random_network, no_bond_crosses_a_hole_or_a_slit) {
  const auto region = pm::make_difference(
      plate_with_hole(), pm::make_rectangle({-r0, 4.85 * r0}, {12 * r0, 5.15 * r0}));
  const auto n = pm::generate_random_network(spec2(4), *region);
  std::size_t into_hole = 0, across_slit = 0;
  for (std::size_t b = 0; b < n.bond_i.size(); ++b) {
    const pm::Vec3 a = n.position[n.bond_i[b]], c = n.position[n.bond_j[b]];
    EXPECT_TRUE(region->contains(0.5 * (a + c), 0));
    for (int k = 1; k < 100; ++k) {
      const pm::Vec3 x = a + (k / 100.0) * (c - a);
      if (std::hypot(x[0] - 20 * r0, x[1] - 15 * r0) < 6 * r0 - 0.02 * r0) {
        ++into_hole;
        break;
      }
    }
    // Endpoints on either side of the slit, away from its tip.
    if (std::max(a[0], c[0]) < 11 * r0 && (a[1] - 5 * r0) * (c[1] - 5 * r0) < 0) {
      ++across_slit;
    }
  }
  EXPECT_EQ(into_hole, 0u);
  EXPECT_EQ(across_slit, 0u);
}

// Degrees and bond lengths of the networks (printed for doc/model.md).
TEST(random_network, degrees_and_bond_lengths) {
  for (int dim : {2, 3}) {
    const auto region = dim == 2 ? pm::make_rectangle({0, 0}, {120 * r0, 120 * r0})
                                 : pm::make_box(3, {0, 0, 0}, {24 * r0, 24 * r0, 24 * r0});
    const auto s = dim == 2 ? spec2(6) : spec3(6);
    const auto n = pm::generate_random_network(s, *region);
    const auto deg = degrees(n);
    double all = 0, inner = 0, len = 0;
    std::size_t n_inner = 0;
    for (std::size_t i = 0; i < n.size(); ++i) {
      all += deg[i];
      bool far = true; // at least 3 r0 from the region's edges
      for (int a = 0; a < dim; ++a)
        far = far && n.position[i][a] > 3 * r0 && n.position[i][a] < (dim == 2 ? 117 : 21) * r0;
      if (far) {
        inner += deg[i];
        ++n_inner;
      }
    }
    for (double l : n.bond_length)
      len += l;
    all /= static_cast<double>(n.size());
    inner /= static_cast<double>(n_inner);
    len /= static_cast<double>(n.bond_length.size()) * r0;
    const auto [lo, hi] = std::minmax_element(deg.begin(), deg.end());
    std::printf("%d-D: %zu sites, %zu bonds; degree mean %.3f (interior %.3f), min %d, max %d "
                "(max_degree() %d); mean bond length %.4f r0\n",
                dim, n.size(), n.bond_i.size(), all, inner, *lo, *hi, n.max_degree(), len);
    EXPECT_EQ(*hi, n.max_degree());
    if (dim == 2) {
      EXPECT_NEAR(inner, 6.0, 0.1); // Euler: a planar triangulation has mean degree 6
      EXPECT_GE(*lo, 2);
      EXPECT_LE(*hi, 12);
    } else {
      // Below the Poisson-Delaunay 2 + 48 pi^2 / 35 = 15.54: the hard core takes some
      // (measured 15.16 with every facet kept, the default; 13.4 with min_facet = 0.02 r0^2,
      // where about 10 % of the edges are slivers).
      EXPECT_NEAR(inner, 15.2, 0.6);
      EXPECT_LE(*hi, 30);
    }
    EXPECT_GT(len, 1.0);
    EXPECT_LT(len, 1.3);
  }
}

// For a cell that is not cut and keeps all its Delaunay edges, sum_j facet_ij n_ij = 0 (the
// divergence theorem on the cell; what makes uniform dilation an exact equilibrium of
// k_ij ~ facet_ij / length_ij). Checked on the network's own bonds and facets.
TEST(random_network, divergence_identity_on_uncut_cells) {
  for (int dim : {2, 3}) {
    const auto region =
        dim == 2 ? plate_with_hole() : pm::make_box(3, {0, 0, 0}, {14 * r0, 12 * r0, 10 * r0});
    auto s = dim == 2 ? spec2(9) : spec3(9);
    s.min_facet = 0;         // keep every facet ...
    s.max_bond_length = 1e3; // ... and every length, so the identity can close
    const auto n = pm::generate_random_network(s, *region);
    const auto edges = dim == 2 ? pm::detail::delaunay_edges_2d(n.position)
                                : pm::detail::delaunay_edges_3d(n.position);
    std::vector<int> delaunay_degree(n.size(), 0);
    for (std::size_t e = 0; e < edges.i.size(); ++e) {
      ++delaunay_degree[edges.i[e]];
      ++delaunay_degree[edges.j[e]];
    }
    const auto deg = degrees(n);
    std::vector<pm::Vec3> flux(n.size(), pm::Vec3{0, 0, 0});
    std::vector<double> total(n.size(), 0);
    for (std::size_t b = 0; b < n.bond_i.size(); ++b) {
      const auto i = n.bond_i[b], j = n.bond_j[b];
      const pm::Vec3 nij = (1 / n.bond_length[b]) * (n.position[j] - n.position[i]);
      flux[i] = flux[i] + n.facet_measure[b] * nij;
      flux[j] = flux[j] - n.facet_measure[b] * nij;
      total[i] += n.facet_measure[b];
      total[j] += n.facet_measure[b];
    }
    std::size_t checked = 0;
    double worst = 0;
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (n.cell_clipped[i] || deg[i] != delaunay_degree[i])
        continue;
      ++checked;
      worst = std::max(worst, pm::norm(flux[i]) / total[i]);
    }
    EXPECT_LT(worst, 1e-10);
    EXPECT_GT(checked, n.size() / 3);
    std::printf("%d-D: identity checked on %zu of %zu cells, worst |sum facet n| / sum facet = "
                "%.2e\n",
                dim, checked, n.size(), worst);
  }
}

// voro++'s neighbours (3-D cells) and CGAL's Delaunay edges are the same graph away from the
// container's walls; every bond is a voro++ face of at least min_facet.
TEST(random_network, voro_neighbours_match_cgal_edges) {
  const double L = 16 * r0;
  const auto box = pm::make_box(3, {0, 0, 0}, {L, L, L});
  const auto s = spec3(12);
  const auto n = pm::generate_random_network(s, *box);
  const auto edges = pm::detail::delaunay_edges_3d(n.position);
  const auto cells = pm::detail::voronoi_cells_3d(n.position, *box, r0);
  std::set<std::pair<std::uint32_t, std::uint32_t>> cgal, voro, voro_big;
  for (std::size_t e = 0; e < edges.i.size(); ++e)
    cgal.emplace(edges.i[e], edges.j[e]);
  for (std::uint32_t c = 0; c < n.size(); ++c)
    for (std::size_t f = cells.face_offset[c]; f < cells.face_offset[c + 1]; ++f) {
      const auto pr = std::minmax(c, cells.face_neighbour[f]);
      voro.insert(pr);
      if (cells.face_measure[f] >= s.min_facet * r0 * r0)
        voro_big.insert(pr);
    }
  auto interior = [&](std::uint32_t i) {
    for (int a = 0; a < 3; ++a)
      if (n.position[i][a] < 3 * r0 || n.position[i][a] > L - 3 * r0)
        return false;
    return true;
  };
  std::size_t compared = 0, small = 0;
  for (const auto& pr : voro)
    EXPECT_TRUE(cgal.count(pr)) << pr.first << "-" << pr.second << " is a voro++ face only";
  for (const auto& pr : cgal) {
    if (!interior(pr.first) || !interior(pr.second))
      continue;
    ++compared;
    EXPECT_TRUE(voro.count(pr)) << pr.first << "-" << pr.second << " is a CGAL edge only";
    small += voro_big.count(pr) ? 0 : 1;
  }
  // The bonds: the CGAL edges with a voro++ face >= min_facet (a box keeps all lengths <= 2 r0).
  std::set<std::pair<std::uint32_t, std::uint32_t>> bonds;
  for (std::size_t b = 0; b < n.bond_i.size(); ++b) {
    bonds.emplace(n.bond_i[b], n.bond_j[b]);
    EXPECT_TRUE(voro_big.count({n.bond_i[b], n.bond_j[b]}));
  }
  for (const auto& pr : voro_big) {
    if (pm::norm(n.position[pr.second] - n.position[pr.first]) <= s.max_bond_length * r0) {
      EXPECT_TRUE(bonds.count(pr));
    }
  }
  EXPECT_GT(compared, 1000u);
  std::printf("%zu interior CGAL edges compared, all voro++ faces; %zu (%.2f %%) below "
              "min_facet = %.2f r0^2\n",
              compared, small, 100.0 * static_cast<double>(small) / static_cast<double>(compared),
              s.min_facet);
}

class NoOutline : public pm::Region {
public:
  bool contains(const pm::Vec3& p, double) const override {
    return p[0] * p[0] + p[1] * p[1] <= 1e-4;
  }
  pm::Bounds bounds() const override { return {{-0.01, -0.01, 0}, {0.01, 0.01, 0}}; }
  int dim() const override { return 2; }
};

TEST(random_network, clear_errors) {
  const auto plate = plate_with_hole();
  auto expect_throw = [](const pm::RandomNetworkSpec& s, const pm::Region& r, const char* what) {
    try {
      (void)pm::generate_random_network(s, r);
      ADD_FAILURE() << "no error, expected: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  auto s = spec2();
  s.r0 = 0;
  expect_throw(s, *plate, "r0 must be");
  s = spec2();
  s.dim = 4;
  expect_throw(s, *plate, "dim must be 2 or 3");
  expect_throw(spec3(), *plate, "the region is 2-D");
  s = spec2();
  s.min_distance = 1.2;
  expect_throw(s, *plate, "min_distance must lie");
  s = spec2();
  s.max_bond_length = 0.5;
  expect_throw(s, *plate, "max_bond_length");
  s = spec2();
  s.min_facet = -1;
  expect_throw(s, *plate, "min_facet");
  expect_throw(spec2(), NoOutline(), "needs a polygonal outline");
  s = spec2();
  s.min_distance = 0.95; // coverage 0.82 > the jamming limit 0.547
  expect_throw(s, *plate, "above the jamming coverage 0.547");
  s = spec3();
  s.min_distance = 0.85; // 0.418 > 0.3841
  expect_throw(s, *pm::make_box(3, {0, 0, 0}, {8 * r0, 8 * r0, 8 * r0}),
               "above the jamming coverage 0.3841");
  // Below the jamming limit the dart budget ends it: twice the sites a region can hold
  // (the jamming check is generate_random_network's, not this stage's).
  try {
    (void)pm::detail::poisson_disc_sites(spec2(), *pm::make_rectangle({0, 0}, {20 * r0, 20 * r0}),
                                         924);
    ADD_FAILURE() << "no error for 924 sites in 20 x 20 r0 at 0.7 r0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("of 924 sites placed at min_distance 0.7"),
              std::string::npos)
        << e.what();
  }
}

} // namespace
