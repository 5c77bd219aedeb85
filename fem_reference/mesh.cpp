// Model<dim>::make_mesh: the coarse triangulation from a MeshSpec (deal.II generators, gmsh
// for polygon outlines, or a .msh file), then global refinement.
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <unistd.h>

#include "fem_reference/detail/gmsh_mesher.hpp"
#include "fem_reference/detail/model.hpp"
#include "pm/errors.hpp"

namespace fem::detail {
namespace {

template <int dim> dealii::Point<dim> to_point(const Point& p) {
  dealii::Point<dim> q;
  for (int d = 0; d < dim; ++d)
    q[d] = p[d];
  return q;
}

template <int dim> void read_msh(dealii::Triangulation<dim>& tria, const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw pm::OutputError("fem mesh: cannot read " + path);
  dealii::GridIn<dim> grid_in;
  grid_in.attach_triangulation(tria);
  try {
    grid_in.read_msh(in);
  } catch (const std::exception& e) {
    throw pm::ModelError("fem mesh: cannot read " + path + ": " + e.what());
  }
}

using P2 = std::array<double, 2>;
using Ring = std::vector<P2>;

// Squared distance from x to segment [a, b] and the nearest point on it.
double nearest_on_segment(const P2& a, const P2& b, const dealii::Point<2>& x, P2& q) {
  const double ex = b[0] - a[0], ey = b[1] - a[1];
  const double l2 = ex * ex + ey * ey;
  double s = l2 > 0 ? ((x[0] - a[0]) * ex + (x[1] - a[1]) * ey) / l2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  q = {a[0] + s * ex, a[1] + s * ey};
  return (x[0] - q[0]) * (x[0] - q[0]) + (x[1] - q[1]) * (x[1] - q[1]);
}

// The specimen's outline rings (body and inclusion interfaces) as a manifold: a new point on
// a face is the weighted mean of its surrounding points projected onto the ring nearest to
// all of them, so refined boundary and interface vertices lie on the outline (discs and
// ellipses to the outline's chord error, 1e-4 of the radius).
class OutlineManifold final : public dealii::Manifold<2> {
public:
  explicit OutlineManifold(std::shared_ptr<const std::vector<Ring>> rings)
      : rings_(std::move(rings)) {}
  std::unique_ptr<dealii::Manifold<2>> clone() const override {
    return std::make_unique<OutlineManifold>(rings_);
  }
  double distance2(std::size_t r, const dealii::Point<2>& x, P2& q) const {
    const Ring& ring = (*rings_)[r];
    double best = std::numeric_limits<double>::infinity();
    P2 t{};
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const double d = nearest_on_segment(ring[i], ring[(i + 1) % ring.size()], x, t);
      if (d < best) {
        best = d;
        q = t;
      }
    }
    return best;
  }
  dealii::Point<2> get_new_point(const dealii::ArrayView<const dealii::Point<2>>& points,
                                 const dealii::ArrayView<const double>& weights) const override {
    dealii::Point<2> p;
    for (std::size_t i = 0; i < points.size(); ++i)
      p += weights[i] * points[i];
    std::size_t ring = 0;
    double best = std::numeric_limits<double>::infinity();
    P2 q{};
    for (std::size_t r = 0; r < rings_->size(); ++r) {
      double sum = 0;
      for (const auto& x : points)
        sum += std::sqrt(distance2(r, x, q));
      if (sum < best) {
        best = sum;
        ring = r;
      }
    }
    distance2(ring, p, q);
    return dealii::Point<2>(q[0], q[1]);
  }

private:
  std::shared_ptr<const std::vector<Ring>> rings_;
};

constexpr dealii::types::manifold_id kOutlineManifold = 1;

// Marks boundary faces, and interior faces whose two vertices lie on one interface ring
// (within tol), with the outline manifold.
void attach_outline(dealii::Triangulation<2>& tria, const MeshSpec& m, double tol) {
  auto rings = std::make_shared<std::vector<Ring>>();
  for (const auto& p : m.polygons) {
    rings->push_back(p.outer);
    for (const auto& h : p.holes)
      rings->push_back(h);
  }
  const std::size_t n_body = rings->size();
  for (const auto& inc : m.inclusions)
    for (const auto& p : inc) {
      rings->push_back(p.outer);
      for (const auto& h : p.holes)
        rings->push_back(h);
    }
  const OutlineManifold manifold(rings);
  // A spline-bounded ring's mesh vertices lie off its sampling polygon by up to the chord
  // error (1e-4 of the radius).
  std::vector<double> ring_tol(rings->size(), tol);
  for (std::size_t r = 0; r < rings->size(); ++r) {
    P2 lo = (*rings)[r][0], hi = lo;
    for (const auto& v : (*rings)[r])
      for (int d = 0; d < 2; ++d) {
        lo[d] = std::min(lo[d], v[d]);
        hi[d] = std::max(hi[d], v[d]);
      }
    ring_tol[r] += 2e-4 * std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
  }
  P2 q{};
  for (const auto& cell : tria.active_cell_iterators())
    for (unsigned f = 0; f < cell->n_faces(); ++f) {
      const auto face = cell->face(f);
      if (face->at_boundary()) {
        face->set_manifold_id(kOutlineManifold);
        continue;
      }
      for (std::size_t r = n_body; r < rings->size(); ++r)
        if (manifold.distance2(r, face->vertex(0), q) <= ring_tol[r] * ring_tol[r] &&
            manifold.distance2(r, face->vertex(1), q) <= ring_tol[r] * ring_tol[r]) {
          face->set_manifold_id(kOutlineManifold);
          break;
        }
    }
  tria.set_manifold(kOutlineManifold, manifold);
}

double outline_area(const std::vector<Polygon>& polygons) {
  auto ring_area = [](const Ring& r) {
    double a = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const auto& p = r[i];
      const auto& q = r[(i + 1) % r.size()];
      a += p[0] * q[1] - q[0] * p[1];
    }
    return std::abs(0.5 * a);
  };
  double area = 0;
  for (const auto& p : polygons) {
    area += ring_area(p.outer);
    for (const auto& h : p.holes)
      area -= ring_area(h);
  }
  return area;
}

} // namespace

template <int dim> void Model<dim>::make_mesh() {
  const MeshSpec& m = problem_.mesh;
  switch (m.kind) {
  case MeshSpec::Kind::Box: {
    std::vector<unsigned> cells(m.cells.begin(), m.cells.begin() + dim);
    for (unsigned c : cells)
      if (c == 0)
        throw pm::ModelError("fem mesh: a box needs at least one cell per axis");
    for (int d = 0; d < dim; ++d)
      if (!(m.hi[d] > m.lo[d]))
        throw pm::ModelError("fem mesh: box hi must exceed lo");
    dealii::GridGenerator::subdivided_hyper_rectangle(tria_, cells, to_point<dim>(m.lo),
                                                      to_point<dim>(m.hi));
    break;
  }
  case MeshSpec::Kind::PlateWithHole: {
    if constexpr (dim != 2)
      throw pm::ModelError("fem mesh: plate_with_hole is 2-D");
    if (!(m.radius > 0 && m.half_width > m.radius))
      throw pm::ModelError("fem mesh: plate_with_hole needs 0 < radius < half_width");
    // The polar (hole) region reaches outer_radius; pads fill the rest of the square.
    const double ring = 0.5 * (m.radius + m.half_width);
    const double pad = m.half_width - ring;
    if (pad > 0)
      dealii::GridGenerator::plate_with_a_hole(tria_, m.radius, ring, pad, pad, pad, pad,
                                               to_point<dim>(m.centre));
    else
      dealii::GridGenerator::plate_with_a_hole(tria_, m.radius, m.half_width, 0, 0, 0, 0,
                                               to_point<dim>(m.centre));
    break;
  }
  case MeshSpec::Kind::QuarterRing: {
    if constexpr (dim != 2)
      throw pm::ModelError("fem mesh: quarter_ring is 2-D");
    if (!(m.radius > 0 && m.outer_radius > m.radius))
      throw pm::ModelError("fem mesh: quarter_ring needs 0 < radius < outer_radius");
    dealii::GridGenerator::quarter_hyper_shell(tria_, to_point<dim>(m.centre), m.radius,
                                               m.outer_radius, 0);
    tria_.set_all_manifold_ids(0);
    tria_.set_manifold(0, dealii::SphericalManifold<dim>(to_point<dim>(m.centre)));
    break;
  }
  case MeshSpec::Kind::Polygons: {
    if constexpr (dim != 2)
      throw pm::ModelError("fem mesh: polygons are 2-D");
    else {
      // gmsh meshes at most max_mesher_cells quadrilaterals; deal.II refines the rest.
      const double area = outline_area(m.polygons);
      double h = m.h;
      while (m.max_mesher_cells > 0 && area / (h * h) > double(m.max_mesher_cells)) {
        h *= 2;
        ++coarse_levels_;
      }
      static int serial = 0;
      const auto path =
          (std::filesystem::temp_directory_path() /
           ("pmfrag_fem_" + std::to_string(::getpid()) + "_" + std::to_string(serial++) + ".msh"))
              .string();
      // A feature narrower than the elements (a sliver between nearly tangent holes, a hole
      // a hair from an edge) can make gmsh fail or return a zero-area quadrilateral; halve
      // the size and try again, up to three times.
      std::string why;
      for (int attempt = 0;; ++attempt) {
        try {
          tria_.clear();
          mesh_polygons(m, h, path);
          read_msh(tria_, path);
          std::remove(path.c_str());
          break;
        } catch (const pm::ModelError& e) {
          std::remove(path.c_str());
          const std::string msg = e.what();
          why += (why.empty() ? "" : "; ") + ("at h = " + std::to_string(h) + " m: ") +
                 (msg.find("cell_measure") != std::string::npos
                      ? std::string("gmsh returned a zero-area element")
                      : msg.substr(0, 300));
          if (attempt == 3)
            throw pm::ModelError("fem mesh: the specimen outline could not be meshed (" + why +
                                 "); a feature of the shape is probably narrower than "
                                 "gmsh can resolve (nearly tangent holes, a hole a hair from "
                                 "an edge)");
          if (coarse_levels_ > 0)
            --coarse_levels_;
          h /= 2;
        }
      }
    }
    break;
  }
  case MeshSpec::Kind::MshFile:
    read_msh(tria_, m.path);
    break;
  }
  // Cells assigned a negative material id are removed (voids cut from a box mesh).
  if (problem_.material_of) {
    std::set<typename dealii::Triangulation<dim>::active_cell_iterator> remove;
    for (const auto& cell : tria_.active_cell_iterators()) {
      const auto c = cell->center();
      Point x{0, 0, 0};
      for (int d = 0; d < dim; ++d)
        x[d] = c[d];
      const int id = problem_.material_of(x);
      if (id < 0)
        remove.insert(cell);
      else
        cell->set_material_id(static_cast<dealii::types::material_id>(id));
    }
    if (!remove.empty()) {
      if (remove.size() == tria_.n_active_cells())
        throw pm::ModelError("fem mesh: every cell lies outside the body");
      dealii::Triangulation<dim> kept;
      dealii::GridGenerator::create_triangulation_with_removed_cells(tria_, remove, kept);
      tria_.clear();
      tria_.copy_triangulation(kept);
    }
  }
  // A piece joined to the rest by no face (an island cut off by holes tangent to each other
  // or to an edge, a staircase in 3-D) has rigid modes nothing holds: K is singular. Refuse
  // it with the pieces named rather than let the solver fail.
  {
    std::map<typename dealii::Triangulation<dim>::active_cell_iterator, unsigned> piece;
    std::vector<std::pair<double, dealii::Point<dim>>> pieces; // area, a centre
    for (const auto& start : tria_.active_cell_iterators()) {
      if (piece.count(start))
        continue;
      const unsigned id = unsigned(pieces.size());
      pieces.push_back({0.0, start->center()});
      std::vector<typename dealii::Triangulation<dim>::active_cell_iterator> stack{start};
      piece[start] = id;
      while (!stack.empty()) {
        const auto c = stack.back();
        stack.pop_back();
        pieces[id].first += c->measure();
        for (unsigned f = 0; f < c->n_faces(); ++f)
          if (!c->at_boundary(f) && piece.emplace(c->neighbor(f), id).second)
            stack.push_back(c->neighbor(f));
      }
    }
    if (pieces.size() > 1) {
      std::string list;
      for (std::size_t k = 0; k < pieces.size() && k < 5; ++k) {
        list +=
            (k ? "; " : "") + std::string("measure ") + std::to_string(pieces[k].first) + " near (";
        for (int d = 0; d < dim; ++d)
          list += (d ? ", " : "") + std::to_string(pieces[k].second[d]);
        list += ")";
      }
      throw pm::ModelError("fem mesh: the specimen falls into " + std::to_string(pieces.size()) +
                           " pieces joined by no element face (" + list +
                           "); a piece cut off by holes that touch each other or an edge "
                           "cannot be held in a continuum: separate or merge those holes");
    }
  }
  if constexpr (dim == 2)
    if (m.kind == MeshSpec::Kind::Polygons)
      attach_outline(tria_, m, 1e-3 * dealii::GridTools::minimal_cell_diameter(tria_));
  const unsigned levels = m.refine + disc_.refine + coarse_levels_;
  stats_.mesher_levels = coarse_levels_;
  tria_.refine_global(levels);
  // Material ids after refinement: children inherit them; re-evaluate at the fine centres
  // so interfaces that cut coarse cells are followed to the fine level.
  if (problem_.material_of && levels > 0)
    for (const auto& cell : tria_.active_cell_iterators()) {
      const auto c = cell->center();
      Point x{0, 0, 0};
      for (int d = 0; d < dim; ++d)
        x[d] = c[d];
      const int id = problem_.material_of(x);
      if (id >= 0)
        cell->set_material_id(static_cast<dealii::types::material_id>(id));
    }
}

template void Model<2>::make_mesh();
template void Model<3>::make_mesh();

} // namespace fem::detail
