// Random networks in 3-D: CGAL's Delaunay tetrahedralisation and voro++'s Voronoi cells, cut
// by the region by sub-sampling (random_network.hpp, rules 1, 4 and 5).
#include <algorithm>
#include <cmath>
#include <utility>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <omp.h>
#include <voro++/voro++.hh>

#include "random_network_detail.hpp"

namespace pm::detail {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, K>;
using Cb = CGAL::Delaunay_triangulation_cell_base_3<K>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Delaunay3 = CGAL::Delaunay_triangulation_3<K, Tds>;

// Sub-sampling of cut cells (rule 4): coarse test grid, fine measuring grid (per axis of
// the cell's bounding box) and sub-triangles per face-triangle edge.
constexpr int kTestGrid = 4;
constexpr int kMeasurePoints = 4096;
constexpr int kFacePoints = 64;
// Kronecker (R_d) sequences: alpha_a = phi_d^-(a+1), phi_d the root > 1 of x^(d+1) = x + 1
// (M. Roberts, "The unreasonable effectiveness of quasirandom sequences", 2018).
constexpr double kPhi3 = 1.2207440846057594754;
constexpr double kAlpha3[3] = {1 / kPhi3, 1 / (kPhi3 * kPhi3), 1 / (kPhi3 * kPhi3 * kPhi3)};
constexpr double kPhi2 = 1.3247179572447460260;
constexpr double kAlpha2[2] = {1 / kPhi2, 1 / (kPhi2 * kPhi2)};

struct CellGeometry {
  std::vector<double> vert;   // absolute x, y, z per vertex
  std::vector<int> face_vert; // voro++ layout: count, then the vertex ids, per face
  std::vector<double> normal; // unit outward normal per face
  std::vector<double> offset; // plane: normal . x <= offset
  double lo[3], hi[3];

  void planes() {
    offset.clear();
    std::size_t k = 0;
    for (std::size_t f = 0; k < face_vert.size(); ++f) {
      const std::size_t v = static_cast<std::size_t>(face_vert[k + 1]);
      offset.push_back(normal[3 * f] * vert[3 * v] + normal[3 * f + 1] * vert[3 * v + 1] +
                       normal[3 * f + 2] * vert[3 * v + 2]);
      k += static_cast<std::size_t>(face_vert[k]) + 1;
    }
    for (int a = 0; a < 3; ++a) {
      lo[a] = hi[a] = vert[static_cast<std::size_t>(a)];
    }
    for (std::size_t v = 0; 3 * v < vert.size(); ++v)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], vert[3 * v + a]);
        hi[a] = std::max(hi[a], vert[3 * v + a]);
      }
  }
  bool inside(const Vec3& x) const {
    for (std::size_t f = 0; f < offset.size(); ++f)
      if (normal[3 * f] * x[0] + normal[3 * f + 1] * x[1] + normal[3 * f + 2] * x[2] > offset[f])
        return false;
    return true;
  }
  // Midpoint rule on g^3 points over the bounding box: (points in the cell, and in the region).
  std::pair<std::size_t, std::size_t> sample_grid(const Region& region, int g) const {
    std::size_t in_cell = 0, in_both = 0;
    const double h[3] = {(hi[0] - lo[0]) / g, (hi[1] - lo[1]) / g, (hi[2] - lo[2]) / g};
    for (int k = 0; k < g; ++k)
      for (int j = 0; j < g; ++j)
        for (int i = 0; i < g; ++i) {
          const Vec3 x{lo[0] + (i + 0.5) * h[0], lo[1] + (j + 0.5) * h[1],
                       lo[2] + (k + 0.5) * h[2]};
          if (!inside(x))
            continue;
          ++in_cell;
          if (region.contains(x, 0))
            ++in_both;
        }
    return {in_cell, in_both};
  }
  // The same with the first m points of the R3 Kronecker sequence frac(1/2 + k alpha) over the
  // bounding box: unlike a grid its points never line up with a flat boundary (a grid's
  // rows along a cylinder's cap cost 3e-3 of its volume at 16 points per axis).
  std::pair<std::size_t, std::size_t> sample_kronecker(const Region& region, int m) const {
    std::size_t in_cell = 0, in_both = 0;
    double u[3] = {0.5, 0.5, 0.5};
    for (int k = 0; k < m; ++k) {
      Vec3 x;
      for (int a = 0; a < 3; ++a) {
        u[a] += kAlpha3[a];
        u[a] -= std::floor(u[a]);
        x[a] = lo[a] + u[a] * (hi[a] - lo[a]);
      }
      if (!inside(x))
        continue;
      ++in_cell;
      if (region.contains(x, 0))
        ++in_both;
    }
    return {in_cell, in_both};
  }
};

Vec3 vertex(const CellGeometry& c, int v) {
  const std::size_t b = 3 * static_cast<std::size_t>(v);
  return {c.vert[b], c.vert[b + 1], c.vert[b + 2]};
}

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// The area of face polygon ids[0..k) inside the region: each fan triangle's area times the
// share of its g^2 sub-triangle centroids that the region contains.
bool lexicographic_less(const Vec3& u, const Vec3& w) {
  return u[0] < w[0] || (u[0] == w[0] && (u[1] < w[1] || (u[1] == w[1] && u[2] < w[2])));
}

// The fan starts at the lexicographically smallest vertex, so the two cells sharing a face
// (which list it in opposite orders) sample the same points.
double clipped_face_area(const CellGeometry& c, const int* ids, int k, const Region& region,
                         int m) {
  int first = 0;
  for (int t = 1; t < k; ++t)
    if (lexicographic_less(vertex(c, ids[t]), vertex(c, ids[first])))
      first = t;
  double area = 0;
  const Vec3 a = vertex(c, ids[first]);
  for (int t = 1; t + 1 < k; ++t) {
    Vec3 b = vertex(c, ids[(first + t) % k]), d = vertex(c, ids[(first + t + 1) % k]);
    if (lexicographic_less(d, b))
      std::swap(b, d); // the same (e1, e2) from both sides
    const Vec3 e1 = b - a, e2 = d - a;
    const double at = 0.5 * norm(cross(e1, e2));
    // R2 Kronecker points in the unit square, folded onto the triangle u + v <= 1.
    int in = 0;
    double u = 0.5, v = 0.5;
    for (int q = 0; q < m; ++q) {
      u += kAlpha2[0];
      u -= std::floor(u);
      v += kAlpha2[1];
      v -= std::floor(v);
      const double uu = u + v > 1 ? 1 - u : u, vv = u + v > 1 ? 1 - v : v;
      in += region.contains(a + uu * e1 + vv * e2, 0) ? 1 : 0;
    }
    area += at * in / m;
  }
  return area;
}

} // namespace

EdgeList delaunay_edges_3d(const std::vector<Vec3>& p) {
  std::vector<std::pair<K::Point_3, std::uint32_t>> pts;
  pts.reserve(p.size());
  for (std::size_t s = 0; s < p.size(); ++s)
    pts.emplace_back(K::Point_3(p[s][0], p[s][1], p[s][2]), static_cast<std::uint32_t>(s));
  const Delaunay3 dt(pts.begin(), pts.end());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> e;
  e.reserve(8 * p.size());
  for (auto it = dt.finite_edges_begin(); it != dt.finite_edges_end(); ++it) {
    const std::uint32_t a = it->first->vertex(it->second)->info();
    const std::uint32_t b = it->first->vertex(it->third)->info();
    e.emplace_back(std::min(a, b), std::max(a, b));
  }
  return sorted_edge_list(std::move(e));
}

double estimated_volume(const Region& region, double r0) {
  const Bounds b = region.bounds();
  int n[3];
  double h[3];
  for (int a = 0; a < 3; ++a) {
    n[a] = std::max(1, static_cast<int>(std::ceil((b.hi[a] - b.lo[a]) / (0.25 * r0))));
    h[a] = (b.hi[a] - b.lo[a]) / n[a];
  }
  std::size_t in = 0;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        in += region.contains({b.lo[0] + (i + 0.5) * h[0], b.lo[1] + (j + 0.5) * h[1],
                               b.lo[2] + (k + 0.5) * h[2]},
                              0)
                  ? 1
                  : 0;
  const std::size_t all = static_cast<std::size_t>(n[0]) * n[1] * n[2];
  if (in == all)
    return (b.hi[0] - b.lo[0]) * (b.hi[1] - b.lo[1]) * (b.hi[2] - b.lo[2]);
  return static_cast<double>(in) * h[0] * h[1] * h[2];
}

VoronoiCells voronoi_cells_3d(const std::vector<Vec3>& p, const Region& region, double r0) {
  const std::size_t n = p.size();
  const Bounds b = region.bounds();
  const double ext[3] = {b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]};
  // About 5 sites per voro++ block, as its documentation advises.
  const double block = std::cbrt(5 * ext[0] * ext[1] * ext[2] / static_cast<double>(n));
  int nb[3];
  for (int a = 0; a < 3; ++a)
    nb[a] = std::clamp(static_cast<int>(std::round(ext[a] / block)), 1, 1 << 10);
  // voro++ works in units of r0 from the box's low corner: its plane tolerance (1e-11, absolute)
  // is then relative to the spacing whatever the unit of length.
  const double inv = 1 / r0;
  voro::container con(0, ext[0] * inv, 0, ext[1] * inv, 0, ext[2] * inv, nb[0], nb[1], nb[2], false,
                      false, false, 8);
  for (std::size_t s = 0; s < n; ++s)
    con.put(static_cast<int>(s), (p[s][0] - b.lo[0]) * inv, (p[s][1] - b.lo[1]) * inv,
            (p[s][2] - b.lo[2]) * inv);
  const double r2 = r0 * r0, r3 = r2 * r0;

  VoronoiCells cells;
  cells.measure.assign(n, 0.0);
  cells.clipped.assign(n, 0);
  std::vector<std::uint32_t> count(n, 0);
  std::vector<std::size_t> first(n, 0);
  std::vector<std::uint8_t> done(n, 0), thread_of(n, 0);
  // Faces per thread, appended cell by cell; gathered into CSR below.
  const int threads = std::min(omp_get_max_threads(), 255);
  std::vector<std::vector<std::uint32_t>> fnb(static_cast<std::size_t>(threads));
  std::vector<std::vector<double>> fm(static_cast<std::size_t>(threads));
  const double vertex_tol = 1e-9 * r0;
  const int nxyz = nb[0] * nb[1] * nb[2];

  // One voro_compute per thread (the container's own is shared state); the container is only
  // read. Each cell depends on the container alone, so the result is the same for any
  // number of threads.
#pragma omp parallel num_threads(threads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    voro::voro_compute<voro::container> compute(con, nb[0], nb[1], nb[2]);
    voro::voronoicell_neighbor vc;
    CellGeometry g;
    std::vector<int> neighbours;
    std::vector<double> areas;
#pragma omp for schedule(dynamic, 8)
    for (int ijk = 0; ijk < nxyz; ++ijk) {
      const int ci = ijk % nb[0], cj = (ijk / nb[0]) % nb[1], ck = ijk / (nb[0] * nb[1]);
      for (int q = 0; q < con.co[ijk]; ++q) {
        if (!compute.compute_cell(vc, ijk, q, ci, cj, ck))
          continue;
        const std::size_t s = static_cast<std::size_t>(con.id[ijk][q]);
        vc.neighbors(neighbours);
        vc.face_areas(areas);
        // Vertices back in metres, about the site itself (not its rescaled copy).
        vc.vertices(g.vert);
        for (std::size_t k = 0; k < g.vert.size(); ++k)
          g.vert[k] = p[s][static_cast<int>(k % 3)] + g.vert[k] * r0;
        vc.face_vertices(g.face_vert);
        vc.normals(g.normal);
        g.planes();
        bool cut = false;
        for (std::size_t v = 0; 3 * v < g.vert.size() && !cut; ++v)
          cut = !region.contains({g.vert[3 * v], g.vert[3 * v + 1], g.vert[3 * v + 2]}, vertex_tol);
        if (!cut) {
          const auto [in_cell, in_both] = g.sample_grid(region, kTestGrid);
          cut = in_both < in_cell;
        }
        const double volume = vc.volume() * r3;
        first[s] = fnb[t].size();
        thread_of[s] = static_cast<std::uint8_t>(t);
        done[s] = 1;
        // A face on a container wall lies on the region's boundary (the region's box).
        bool on_wall = false;
        for (int nbr : neighbours)
          on_wall = on_wall || nbr < 0;
        cells.clipped[s] = cut || on_wall ? 1 : 0;
        if (!cut) {
          cells.measure[s] = volume;
          for (std::size_t f = 0; f < neighbours.size(); ++f)
            if (neighbours[f] >= 0) {
              fnb[t].push_back(static_cast<std::uint32_t>(neighbours[f]));
              fm[t].push_back(areas[f] * r2);
            }
        } else {
          const auto [in_cell, in_both] = g.sample_kronecker(region, kMeasurePoints);
          cells.measure[s] =
              in_cell > 0 ? volume * static_cast<double>(in_both) / static_cast<double>(in_cell)
                          : 0;
          std::size_t k = 0;
          for (std::size_t f = 0; f < neighbours.size(); ++f) {
            const int nv = g.face_vert[k];
            if (neighbours[f] >= 0) {
              fnb[t].push_back(static_cast<std::uint32_t>(neighbours[f]));
              fm[t].push_back(clipped_face_area(g, &g.face_vert[k + 1], nv, region, kFacePoints));
            }
            k += static_cast<std::size_t>(nv) + 1;
          }
        }
        count[s] = static_cast<std::uint32_t>(fnb[t].size() - first[s]);
      }
    }
  }
  for (std::size_t s = 0; s < n; ++s)
    if (!done[s])
      throw std::invalid_argument("random network: voro++ computed no cell for site " +
                                  std::to_string(s));
  cells.face_offset.assign(n + 1, 0);
  for (std::size_t s = 0; s < n; ++s)
    cells.face_offset[s + 1] = cells.face_offset[s] + count[s];
  cells.face_neighbour.resize(cells.face_offset[n]);
  cells.face_measure.resize(cells.face_offset[n]);
  for (std::size_t s = 0; s < n; ++s)
    for (std::uint32_t f = 0; f < count[s]; ++f) {
      cells.face_neighbour[cells.face_offset[s] + f] = fnb[thread_of[s]][first[s] + f];
      cells.face_measure[cells.face_offset[s] + f] = fm[thread_of[s]][first[s] + f];
    }
  return cells;
}

} // namespace pm::detail
