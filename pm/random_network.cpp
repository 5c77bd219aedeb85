// Random networks: spec checks, Poisson-disc sites, Hilbert order and the bond rules
// (random_network.hpp). The triangulations and Voronoi cells are in random_network_2d.cpp
// and random_network_3d.cpp.
#include "random_network.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "random_network_detail.hpp"
#include "shapes.hpp"

namespace pm {
namespace {

constexpr std::size_t kMaxConsecutiveRejections = std::size_t{1} << 22;
// And at most this many darts per site in all (measured: about 170 at the default 0.7 r0 in
// 2-D, 1 800 at 0.76 r0, 96 % of the jamming coverage), so a spec just below jamming fails
// in seconds instead of creeping on.
constexpr double kMaxDartsPerSite = 8192;
// Random sequential addition's jamming coverage (fraction of the measure covered by the
// discs / balls of diameter d): 0.547 in 2-D (Feder 1980), 0.3841 in 3-D (Talbot et al.
// 1991). A target above it is refused at once.
constexpr double kJammingCoverage[2] = {0.547, 0.3841};
// Background grids larger than this are refused (a region tiny compared with its box).
constexpr std::size_t kMaxGridCells = std::size_t{1} << 31;

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

void check_spec(const RandomNetworkSpec& s, const Region& region) {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("random network: " + what);
  };
  if (s.dim != 2 && s.dim != 3)
    bad("dim must be 2 or 3, got " + std::to_string(s.dim));
  if (region.dim() != s.dim)
    bad("the region is " + std::to_string(region.dim()) + "-D but the network is " +
        std::to_string(s.dim) + "-D");
  if (!(std::isfinite(s.r0) && s.r0 > 0))
    bad("r0 must be a finite length > 0 [m], got " + num(s.r0));
  if (!(std::isfinite(s.min_distance) && s.min_distance > 0 && s.min_distance < 1))
    bad("min_distance must lie in (0, 1) [r0], got " + num(s.min_distance));
  if (!(std::isfinite(s.max_bond_length) && s.max_bond_length >= 1))
    bad("max_bond_length must be finite and >= 1 [r0], got " + num(s.max_bond_length));
  if (!(std::isfinite(s.min_facet) && s.min_facet >= 0 && s.min_facet < 1))
    bad("min_facet must lie in [0, 1) [r0^(dim-1)], got " + num(s.min_facet));
  const Bounds b = region.bounds();
  for (int a = 0; a < s.dim; ++a)
    if (!(std::isfinite(b.lo[a]) && std::isfinite(b.hi[a]) && b.hi[a] > b.lo[a]))
      bad("the region's bounding box is empty or not finite");
}

double uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Skilling's transpose form of the Hilbert index ("Programming the Hilbert curve", AIP
// Conf. Proc. 707, 2004), then interleaved into one key, most significant bit first.
std::uint64_t hilbert_key(std::uint32_t* x, int n, int bits) {
  const std::uint32_t m = std::uint32_t{1} << (bits - 1);
  for (std::uint32_t q = m; q > 1; q >>= 1) {
    const std::uint32_t p = q - 1;
    for (int i = 0; i < n; ++i) {
      if (x[i] & q) {
        x[0] ^= p;
      } else {
        const std::uint32_t t = (x[0] ^ x[i]) & p;
        x[0] ^= t;
        x[i] ^= t;
      }
    }
  }
  for (int i = 1; i < n; ++i)
    x[i] ^= x[i - 1];
  std::uint32_t t = 0;
  for (std::uint32_t q = m; q > 1; q >>= 1)
    if (x[n - 1] & q)
      t ^= q - 1;
  for (int i = 0; i < n; ++i)
    x[i] ^= t;
  std::uint64_t key = 0;
  for (int b = bits - 1; b >= 0; --b)
    for (int i = 0; i < n; ++i)
      key = (key << 1) | ((x[i] >> b) & 1u);
  return key;
}

} // namespace

int RandomNetwork::max_degree() const {
  std::vector<int> deg(size(), 0);
  for (std::size_t b = 0; b < bond_i.size(); ++b) {
    ++deg[bond_i[b]];
    ++deg[bond_j[b]];
  }
  return deg.empty() ? 0 : *std::max_element(deg.begin(), deg.end());
}

namespace detail {

std::size_t target_site_count(int dim, double r0, double region_measure) {
  const double v0 =
      dim == 2 ? std::sqrt(3.0) / 2 * r0 * r0 : 4 * r0 * r0 * r0 / (3 * std::sqrt(3.0));
  const double n = std::round(region_measure / v0);
  if (!(n >= 1 && n < 4e9))
    throw std::invalid_argument("random network: the region holds " + num(n) +
                                " sites at r0 = " + num(r0) + " m (need 1 to 4e9)");
  return static_cast<std::size_t>(n);
}

std::vector<Vec3> poisson_disc_sites(const RandomNetworkSpec& spec, const Region& region,
                                     std::size_t count) {
  const int dim = spec.dim;
  const Bounds b = region.bounds();
  const double d = spec.min_distance * spec.r0;
  const double d2 = d * d;
  // Cell diagonal <= d: at most one site per cell, and a neighbour closer than d lies within
  // two cells along each axis.
  const double h = d / std::sqrt(static_cast<double>(dim));
  std::size_t n[3] = {1, 1, 1};
  double total = 1;
  for (int a = 0; a < dim; ++a) {
    const double na = std::floor((b.hi[a] - b.lo[a]) / h) + 1;
    total *= na;
    n[a] = static_cast<std::size_t>(std::min(na, 4e9));
  }
  if (total > static_cast<double>(kMaxGridCells))
    throw std::invalid_argument("random network: the region's bounding box needs " + num(total) +
                                " grid cells at min_distance " + num(spec.min_distance) +
                                " r0 (at most 2^31)");
  std::vector<std::int32_t> grid(n[0] * n[1] * n[2], -1);
  std::vector<Vec3> sites;
  sites.reserve(count);
  std::mt19937_64 rng(spec.seed);
  const double ext[3] = {b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], dim == 3 ? b.hi[2] - b.lo[2] : 0.0};
  std::size_t rejected = 0, darts = 0;
  const double budget = std::max(static_cast<double>(kMaxConsecutiveRejections),
                                 kMaxDartsPerSite * static_cast<double>(count));
  while (sites.size() < count) {
    if (rejected >= kMaxConsecutiveRejections || static_cast<double>(darts) > budget)
      throw std::invalid_argument(
          "random network: only " + std::to_string(sites.size()) + " of " + std::to_string(count) +
          " sites placed at min_distance " + num(spec.min_distance) + " r0 (" +
          std::to_string(rejected) + " darts in a row rejected, " + std::to_string(darts) +
          " in all); lower min_distance (random sequential addition jams at a coverage of "
          "about 0.547 in 2-D, 0.384 in 3-D; the default 0.7 gives 0.444 and 0.233)");
    Vec3 p{0, 0, 0};
    std::size_t c[3] = {0, 0, 0};
    bool in_box = true;
    for (int a = 0; a < dim; ++a) {
      p[a] = b.lo[a] + uniform(rng) * ext[a];
      const double fa = std::floor((p[a] - b.lo[a]) / h);
      c[a] = static_cast<std::size_t>(std::max(0.0, fa));
      in_box = in_box && p[a] < b.hi[a] && c[a] < n[a];
    }
    ++rejected;
    ++darts;
    if (!in_box)
      continue;
    const std::size_t cell = c[0] + n[0] * (c[1] + n[1] * c[2]);
    if (grid[cell] >= 0)
      continue;
    bool free = true;
    const std::size_t z0 = dim == 3 ? (c[2] >= 2 ? c[2] - 2 : 0) : 0;
    const std::size_t z1 = dim == 3 ? std::min(c[2] + 2, n[2] - 1) : 0;
    const std::size_t y0 = c[1] >= 2 ? c[1] - 2 : 0, y1 = std::min(c[1] + 2, n[1] - 1);
    const std::size_t x0 = c[0] >= 2 ? c[0] - 2 : 0, x1 = std::min(c[0] + 2, n[0] - 1);
    for (std::size_t z = z0; z <= z1 && free; ++z)
      for (std::size_t y = y0; y <= y1 && free; ++y)
        for (std::size_t x = x0; x <= x1; ++x) {
          const std::int32_t s = grid[x + n[0] * (y + n[1] * z)];
          if (s < 0)
            continue;
          const Vec3 e = sites[static_cast<std::size_t>(s)] - p;
          if (dot(e, e) < d2) {
            free = false;
            break;
          }
        }
    if (!free || !region.contains(p, 0))
      continue;
    grid[cell] = static_cast<std::int32_t>(sites.size());
    sites.push_back(p);
    rejected = 0;
  }
  return sites;
}

std::vector<std::uint32_t> hilbert_order(const std::vector<Vec3>& p, int dim, const Vec3& lo,
                                         double cell) {
  double max_index = 0;
  for (const Vec3& x : p)
    for (int a = 0; a < dim; ++a)
      max_index = std::max(max_index, std::floor((x[a] - lo[a]) / cell));
  int bits = 1;
  while (bits < 64 / dim && std::ldexp(1.0, bits) <= max_index)
    ++bits;
  const double top = std::ldexp(1.0, bits) - 1;
  std::vector<std::uint64_t> key(p.size());
  for (std::size_t s = 0; s < p.size(); ++s) {
    std::uint32_t x[3] = {0, 0, 0};
    for (int a = 0; a < dim; ++a)
      x[a] = static_cast<std::uint32_t>(std::clamp(std::floor((p[s][a] - lo[a]) / cell), 0.0, top));
    key[s] = hilbert_key(x, dim, bits);
  }
  std::vector<std::uint32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

EdgeList sorted_edge_list(std::vector<std::pair<std::uint32_t, std::uint32_t>> edges) {
  std::sort(edges.begin(), edges.end());
  EdgeList out;
  out.i.reserve(edges.size());
  out.j.reserve(edges.size());
  for (const auto& [a, b] : edges) {
    out.i.push_back(a);
    out.j.push_back(b);
  }
  return out;
}

} // namespace detail

RandomNetwork generate_random_network(const RandomNetworkSpec& spec, const Region& region) {
  check_spec(spec, region);
  const int dim = spec.dim;
  const double r0 = spec.r0;
  std::optional<Outline2D> shape_outline;
  double measure = 0;
  if (dim == 2) {
    shape_outline = outline(region);
    if (!shape_outline)
      throw std::invalid_argument(
          "random network: a 2-D region needs a polygonal outline (a shape or set operation "
          "of pm/shapes.hpp) to clip the Voronoi cells");
    for (const Polygon2D& poly : *shape_outline) {
      auto ring_area = [](const Ring2D& r) {
        double a = 0;
        for (std::size_t k = 0; k < r.size(); ++k) {
          const Point2& u = r[k];
          const Point2& v = r[(k + 1) % r.size()];
          a += u[0] * v[1] - v[0] * u[1];
        }
        return 0.5 * a;
      };
      measure += std::abs(ring_area(poly.outer));
      for (const Ring2D& hole : poly.holes)
        measure -= std::abs(ring_area(hole));
    }
  } else {
    measure = detail::estimated_volume(region, r0);
  }
  const std::size_t count = detail::target_site_count(dim, r0, measure);
  {
    const double half = 0.5 * spec.min_distance * r0;
    const double ball =
        dim == 2 ? std::numbers::pi * half * half : 4.0 / 3 * std::numbers::pi * half * half * half;
    const double coverage = static_cast<double>(count) * ball / measure;
    if (coverage > kJammingCoverage[dim - 2])
      throw std::invalid_argument(
          "random network: min_distance " + num(spec.min_distance) +
          " r0 at the lattice's density covers " + num(coverage) +
          " of the region with discs of that diameter, above the jamming coverage " +
          num(kJammingCoverage[dim - 2]) +
          " of random sequential addition (lower min_distance; the default 0.7 covers " +
          (dim == 2 ? "0.444" : "0.233") + ")");
  }
  std::vector<Vec3> placed = detail::poisson_disc_sites(spec, region, count);
  const Bounds box = region.bounds();
  const std::vector<std::uint32_t> order = detail::hilbert_order(placed, dim, box.lo, r0);

  RandomNetwork net;
  net.dim = dim;
  net.position.resize(count);
  for (std::size_t s = 0; s < count; ++s)
    net.position[s] = placed[order[s]];
  placed = {};

  const detail::EdgeList edges =
      dim == 2 ? detail::delaunay_edges_2d(net.position) : detail::delaunay_edges_3d(net.position);
  const detail::VoronoiCells cells =
      dim == 2 ? detail::voronoi_cells_2d(net.position, edges, *shape_outline, box)
               : detail::voronoi_cells_3d(net.position, region, r0);
  net.cell_measure = cells.measure;
  net.cell_clipped = cells.clipped;
  if (dim == 2) {
    net.region_measure = measure;
  } else {
    // Summed in site order: the same on every run.
    net.region_measure = 0;
    for (double v : cells.measure)
      net.region_measure += v;
  }

  // facet_ij as seen from cell i (for i < j) and from cell j, matched per edge by a lookup in
  // each cell's short face list.
  auto face_of = [&](std::uint32_t c, std::uint32_t other) {
    for (std::size_t f = cells.face_offset[c]; f < cells.face_offset[c + 1]; ++f)
      if (cells.face_neighbour[f] == other)
        return cells.face_measure[f];
    return 0.0;
  };
  const double max_len = spec.max_bond_length * r0;
  const double min_facet = spec.min_facet * (dim == 2 ? r0 : r0 * r0);
  const std::size_t m = edges.i.size();
  net.bond_i.reserve(m);
  net.bond_j.reserve(m);
  net.bond_length.reserve(m);
  net.facet_measure.reserve(m);
  for (std::size_t e = 0; e < m; ++e) {
    const std::uint32_t i = edges.i[e], j = edges.j[e];
    const Vec3& xi = net.position[i];
    const Vec3& xj = net.position[j];
    const double len = norm(xj - xi);
    if (len > max_len)
      continue;
    bool inside = true; // k = 4 is the midpoint
    for (int k = 1; k < 8 && inside; ++k)
      inside = region.contains(xi + (k / 8.0) * (xj - xi), 0);
    if (!inside)
      continue;
    const double facet = 0.5 * (face_of(i, j) + face_of(j, i));
    if (!(facet > 0 && facet >= min_facet))
      continue;
    net.bond_i.push_back(i);
    net.bond_j.push_back(j);
    net.bond_length.push_back(len);
    net.facet_measure.push_back(facet);
  }
  return net;
}

} // namespace pm
