// Model<dim>::make_mesh: the coarse triangulation from a MeshSpec (deal.II generators, gmsh
// for polygon outlines, or a .msh file), then global refinement.
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/manifold_lib.h>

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
    const auto path = (std::filesystem::temp_directory_path() /
                       ("pmfrag_fem_" + std::to_string(::getpid()) + ".msh"))
                          .string();
    mesh_polygons(m, path);
    read_msh(tria_, path);
    std::remove(path.c_str());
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
  tria_.refine_global(m.refine + disc_.refine);
  // Material ids after refinement: children inherit them; re-evaluate at the fine centres
  // so interfaces that cut coarse cells are followed to the fine level.
  if (problem_.material_of && m.refine + disc_.refine > 0)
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
