// gmsh meshing of polygon outlines: each polygon (outer ring and holes) becomes a plane
// surface; inclusion outlines are fragmented with them so element edges follow every
// interface; recombination and one all-quad subdivision give quadrilaterals only.
#include "fem_reference/detail/gmsh_mesher.hpp"

#include <gmsh.h>

#include <stdexcept>
#include <utility>
#include <vector>

#include "pm/errors.hpp"

namespace fem::detail {
namespace {

using Ring = std::vector<std::array<double, 2>>;

int add_loop(const Ring& ring, double h) {
  std::vector<int> points, lines;
  for (const auto& v : ring)
    points.push_back(gmsh::model::occ::addPoint(v[0], v[1], 0.0, h));
  for (std::size_t i = 0; i < points.size(); ++i)
    lines.push_back(gmsh::model::occ::addLine(points[i], points[(i + 1) % points.size()]));
  return gmsh::model::occ::addCurveLoop(lines);
}

std::vector<std::pair<int, int>> add_polygons(const std::vector<Polygon>& polygons, double h) {
  std::vector<std::pair<int, int>> surfaces;
  for (const auto& p : polygons) {
    if (p.outer.size() < 3)
      throw pm::ModelError("fem mesh: a polygon has fewer than 3 vertices");
    std::vector<int> loops{add_loop(p.outer, h)};
    for (const auto& hole : p.holes)
      loops.push_back(add_loop(hole, h));
    surfaces.emplace_back(2, gmsh::model::occ::addPlaneSurface(loops));
  }
  return surfaces;
}

std::string last_error_; // gmsh's last message, kept past finalize

// gmsh is a process-wide singleton: initialise and finalise around one use.
struct GmshSession {
  GmshSession() {
    gmsh::initialize();
    gmsh::option::setNumber("General.Terminal", 0);
  }
  ~GmshSession() {
    try {
      gmsh::logger::getLastError(last_error_);
    } catch (...) {
    }
    gmsh::finalize();
  }
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;
};

} // namespace

void mesh_polygons(const MeshSpec& spec, const std::string& msh_path) {
  if (spec.polygons.empty())
    throw pm::ModelError("fem mesh: no polygons to mesh");
  if (!(spec.h > 0))
    throw pm::ModelError("fem mesh: the element size h must be positive");
  try {
    GmshSession session;
    gmsh::model::add("specimen");
    // The all-quad subdivision halves every edge, so triangulate at 2 h.
    const double h = 2.0 * spec.h;
    auto body = add_polygons(spec.polygons, h);
    std::vector<std::pair<int, int>> tools;
    for (const auto& inc : spec.inclusions) {
      auto s = add_polygons(inc, h);
      tools.insert(tools.end(), s.begin(), s.end());
    }
    if (!tools.empty()) {
      std::vector<std::pair<int, int>> out;
      std::vector<std::vector<std::pair<int, int>>> out_map;
      gmsh::model::occ::fragment(body, tools, out, out_map);
    }
    gmsh::model::occ::synchronize();
    std::vector<std::pair<int, int>> all;
    gmsh::model::getEntities(all, 2);
    std::vector<int> tags;
    for (const auto& [d, t] : all)
      tags.push_back(t);
    gmsh::model::addPhysicalGroup(2, tags, 1);
    gmsh::option::setNumber("Mesh.MeshSizeMax", h);
    gmsh::option::setNumber("Mesh.MeshSizeMin", 0.0);
    // Frontal-Delaunay triangles, recombined (Blossom); gmsh 4.8 crashes in its quad-
    // specific algorithm 8 (backgroundMesh::getAngle), so it is not used.
    gmsh::option::setNumber("Mesh.Algorithm", 6);
    gmsh::option::setNumber("Mesh.RecombineAll", 1);
    gmsh::option::setNumber("Mesh.RecombinationAlgorithm", 1);
    gmsh::option::setNumber("Mesh.SubdivisionAlgorithm", 1); // all quadrilaterals
    gmsh::option::setNumber("Mesh.MshFileVersion", 2.2);
    gmsh::model::mesh::generate(2);
    gmsh::write(msh_path);
  } catch (const pm::Error&) {
    throw;
  } catch (const std::exception& e) {
    throw pm::ModelError(std::string("fem mesh: gmsh failed: ") + e.what());
  } catch (...) {
    throw pm::ModelError("fem mesh: gmsh failed: " + last_error_);
  }
}

} // namespace fem::detail
