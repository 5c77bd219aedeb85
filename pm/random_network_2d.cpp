// Random networks in 2-D: CGAL's Delaunay triangulation and the Voronoi cells clipped to the
// region's outline (random_network.hpp, rules 4 and 5).
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

// As in shapes.cpp: every file including Boost.Geometry must agree on this (ODR).
#define BOOST_GEOMETRY_NO_ROBUSTNESS
#define BOOST_ALLOW_DEPRECATED_HEADERS
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/box.hpp>
#include <boost/geometry/geometries/linestring.hpp>
#include <boost/geometry/geometries/multi_linestring.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/segment.hpp>
#include <boost/geometry/index/rtree.hpp>

#include "random_network_detail.hpp"

namespace pm::detail {
namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint, /*clockwise=*/false, /*closed=*/true>;
using BMultiPolygon = bg::model::multi_polygon<BPolygon>;
using BBox = bg::model::box<BPoint>;
using BSegment = bg::model::segment<BPoint>;
using BLine = bg::model::linestring<BPoint>;
using BMultiLine = bg::model::multi_linestring<BLine>;
using SegmentTree = bgi::rtree<BSegment, bgi::quadratic<16>>;

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb>;
using Delaunay2 = CGAL::Delaunay_triangulation_2<K, Tds>;

constexpr std::uint32_t kNoNeighbour = std::numeric_limits<std::uint32_t>::max();

// A convex polygon in coordinates relative to its site; edge k runs from vertex k to k + 1
// and lies on the bisector of neighbour label[k] (kNoNeighbour: the initial box).
struct CellPolygon {
  std::vector<double> x, y;
  std::vector<std::uint32_t> label;
};

// Keeps the part of c with x nx + y ny <= h (Sutherland-Hodgman); the new edge gets `id`.
void clip(CellPolygon& c, double nx, double ny, double h, std::uint32_t id, CellPolygon& out) {
  out.x.clear();
  out.y.clear();
  out.label.clear();
  const std::size_t m = c.x.size();
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t l = k + 1 == m ? 0 : k + 1;
    const double fa = c.x[k] * nx + c.y[k] * ny - h;
    const double fb = c.x[l] * nx + c.y[l] * ny - h;
    if (fa <= 0) {
      if (fb > 0) {
        if (fa < 0) { // leaves: a, then the crossing starts the new edge
          out.x.push_back(c.x[k]);
          out.y.push_back(c.y[k]);
          out.label.push_back(c.label[k]);
          const double t = fa / (fa - fb);
          out.x.push_back(c.x[k] + t * (c.x[l] - c.x[k]));
          out.y.push_back(c.y[k] + t * (c.y[l] - c.y[k]));
        } else { // a on the line: the new edge starts at a
          out.x.push_back(c.x[k]);
          out.y.push_back(c.y[k]);
        }
        out.label.push_back(id);
      } else {
        out.x.push_back(c.x[k]);
        out.y.push_back(c.y[k]);
        out.label.push_back(c.label[k]);
      }
    } else if (fb < 0) { // enters: the crossing continues the old edge
      const double t = fa / (fa - fb);
      out.x.push_back(c.x[k] + t * (c.x[l] - c.x[k]));
      out.y.push_back(c.y[k] + t * (c.y[l] - c.y[k]));
      out.label.push_back(c.label[k]);
    }
  }
  std::swap(c, out);
}

BMultiPolygon to_boost(const Outline2D& outline) {
  BMultiPolygon mp;
  for (const Polygon2D& p : outline) {
    BPolygon poly;
    for (const Point2& v : p.outer)
      bg::append(poly.outer(), BPoint(v[0], v[1]));
    poly.inners().resize(p.holes.size());
    for (std::size_t h = 0; h < p.holes.size(); ++h)
      for (const Point2& v : p.holes[h])
        bg::append(poly.inners()[h], BPoint(v[0], v[1]));
    bg::correct(poly); // closes the rings, fixes their orientation
    mp.push_back(std::move(poly));
  }
  return mp;
}

SegmentTree segments_of(const BMultiPolygon& mp) {
  std::vector<BSegment> segs;
  auto add_ring = [&](const auto& ring) {
    for (std::size_t k = 0; k + 1 < ring.size(); ++k)
      segs.emplace_back(ring[k], ring[k + 1]);
  };
  for (const BPolygon& p : mp) {
    add_ring(p.outer());
    for (const auto& h : p.inners())
      add_ring(h);
  }
  return SegmentTree(segs.begin(), segs.end()); // packed (STR) construction
}

} // namespace

EdgeList delaunay_edges_2d(const std::vector<Vec3>& p) {
  std::vector<std::pair<K::Point_2, std::uint32_t>> pts;
  pts.reserve(p.size());
  for (std::size_t s = 0; s < p.size(); ++s)
    pts.emplace_back(K::Point_2(p[s][0], p[s][1]), static_cast<std::uint32_t>(s));
  const Delaunay2 dt(pts.begin(), pts.end());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> e;
  e.reserve(3 * p.size());
  for (auto it = dt.finite_edges_begin(); it != dt.finite_edges_end(); ++it) {
    const std::uint32_t a = it->first->vertex(Delaunay2::cw(it->second))->info();
    const std::uint32_t b = it->first->vertex(Delaunay2::ccw(it->second))->info();
    e.emplace_back(std::min(a, b), std::max(a, b));
  }
  return sorted_edge_list(std::move(e));
}

VoronoiCells voronoi_cells_2d(const std::vector<Vec3>& p, const EdgeList& delaunay,
                              const Outline2D& outline, const Bounds& bounds) {
  const std::size_t n = p.size();
  // Neighbours of each site (CSR, ascending).
  std::vector<std::size_t> off(n + 1, 0);
  for (std::size_t e = 0; e < delaunay.i.size(); ++e) {
    ++off[delaunay.i[e] + 1];
    ++off[delaunay.j[e] + 1];
  }
  for (std::size_t s = 0; s < n; ++s)
    off[s + 1] += off[s];
  std::vector<std::uint32_t> nb(off[n]);
  {
    std::vector<std::size_t> fill(off.begin(), off.end() - 1);
    for (std::size_t e = 0; e < delaunay.i.size(); ++e) { // edges sorted: rows come out sorted
      nb[fill[delaunay.i[e]]++] = delaunay.j[e];
      nb[fill[delaunay.j[e]]++] = delaunay.i[e];
    }
    for (std::size_t s = 0; s < n; ++s)
      std::sort(nb.begin() + static_cast<std::ptrdiff_t>(off[s]),
                nb.begin() + static_cast<std::ptrdiff_t>(off[s + 1]));
  }
  const BMultiPolygon shape = to_boost(outline);
  const SegmentTree tree = segments_of(shape);
  // The starting box: the region's box grown by its size, so a hull site's cell reaches past
  // the outline and is cut by it.
  const double pad = std::max(bounds.hi[0] - bounds.lo[0], bounds.hi[1] - bounds.lo[1]);

  VoronoiCells cells;
  cells.measure.assign(n, 0.0);
  cells.clipped.assign(n, 0);
  std::vector<std::uint32_t> face_nb(off[n], kNoNeighbour);
  std::vector<double> face_m(off[n], 0.0);
  std::vector<std::uint32_t> face_count(n, 0);

#pragma omp parallel
  {
    CellPolygon c, tmp;
    BPolygon cell_poly;
    BMultiPolygon piece;
    BLine edge_line;
    BMultiLine edge_piece;
#pragma omp for schedule(dynamic, 512)
    for (std::size_t s = 0; s < n; ++s) {
      const double sx = p[s][0], sy = p[s][1];
      const double x0 = bounds.lo[0] - pad - sx, x1 = bounds.hi[0] + pad - sx;
      const double y0 = bounds.lo[1] - pad - sy, y1 = bounds.hi[1] + pad - sy;
      c.x = {x0, x1, x1, x0};
      c.y = {y0, y0, y1, y1};
      c.label.assign(4, kNoNeighbour);
      for (std::size_t k = off[s]; k < off[s + 1]; ++k) {
        const std::uint32_t j = nb[k];
        const double nx = p[j][0] - sx, ny = p[j][1] - sy;
        clip(c, nx, ny, 0.5 * (nx * nx + ny * ny), j, tmp);
      }
      const std::size_t m = c.x.size();
      double bx0 = c.x[0], bx1 = c.x[0], by0 = c.y[0], by1 = c.y[0];
      for (std::size_t k = 1; k < m; ++k) {
        bx0 = std::min(bx0, c.x[k]);
        bx1 = std::max(bx1, c.x[k]);
        by0 = std::min(by0, c.y[k]);
        by1 = std::max(by1, c.y[k]);
      }
      const BBox box(BPoint(sx + bx0, sy + by0), BPoint(sx + bx1, sy + by1));
      const bool cut = tree.qbegin(bgi::intersects(box)) != tree.qend();
      std::uint32_t nf = 0;
      if (!cut) {
        // Wholly inside the outline (it contains the site and meets no outline segment).
        double a = 0;
        for (std::size_t k = 0; k < m; ++k) {
          const std::size_t l = k + 1 == m ? 0 : k + 1;
          a += c.x[k] * c.y[l] - c.x[l] * c.y[k];
          if (c.label[k] != kNoNeighbour) {
            face_nb[off[s] + nf] = c.label[k];
            face_m[off[s] + nf] = std::hypot(c.x[l] - c.x[k], c.y[l] - c.y[k]);
            ++nf;
          }
        }
        cells.measure[s] = 0.5 * a;
      } else {
        cells.clipped[s] = 1;
        cell_poly.clear();
        for (std::size_t k = 0; k < m; ++k)
          bg::append(cell_poly.outer(), BPoint(sx + c.x[k], sy + c.y[k]));
        bg::append(cell_poly.outer(), BPoint(sx + c.x[0], sy + c.y[0]));
        piece.clear();
        bg::intersection(cell_poly, shape, piece);
        cells.measure[s] = bg::area(piece);
        for (std::size_t k = 0; k < m; ++k) {
          if (c.label[k] == kNoNeighbour)
            continue;
          const std::size_t l = k + 1 == m ? 0 : k + 1;
          edge_line.clear();
          bg::append(edge_line, BPoint(sx + c.x[k], sy + c.y[k]));
          bg::append(edge_line, BPoint(sx + c.x[l], sy + c.y[l]));
          edge_piece.clear();
          bg::intersection(edge_line, shape, edge_piece);
          const double len = static_cast<double>(bg::length(edge_piece));
          if (len > 0) {
            face_nb[off[s] + nf] = c.label[k];
            face_m[off[s] + nf] = len;
            ++nf;
          }
        }
      }
      face_count[s] = nf;
    }
  }
  cells.face_offset.assign(n + 1, 0);
  for (std::size_t s = 0; s < n; ++s)
    cells.face_offset[s + 1] = cells.face_offset[s] + face_count[s];
  cells.face_neighbour.resize(cells.face_offset[n]);
  cells.face_measure.resize(cells.face_offset[n]);
  for (std::size_t s = 0; s < n; ++s)
    for (std::uint32_t f = 0; f < face_count[s]; ++f) {
      cells.face_neighbour[cells.face_offset[s] + f] = face_nb[off[s] + f];
      cells.face_measure[cells.face_offset[s] + f] = face_m[off[s] + f];
    }
  return cells;
}

} // namespace pm::detail
