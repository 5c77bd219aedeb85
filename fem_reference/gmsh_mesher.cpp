// gmsh meshing of polygon outlines, run in a forked child so that a crash inside gmsh becomes
// a pm::ModelError instead of killing the caller. Each polygon (outer ring and holes) becomes
// an OpenCASCADE plane surface; a closed ring sampled from a smooth convex curve (a disc or
// ellipse outline, vertices on the curve) that shares no vertex with another ring becomes one
// periodic spline through its vertices, so the element size along it is free of the sampling;
// other rings are polylines. Inclusion outlines are fragmented in so element edges follow
// every interface; Frontal-Delaunay triangles, Blossom recombination and one all-quad
// subdivision give quadrilaterals only.
#include "fem_reference/detail/gmsh_mesher.hpp"

#include <fcntl.h>
#include <gmsh.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "pm/errors.hpp"

namespace fem::detail {
namespace {

using P2 = std::array<double, 2>;
using Ring = std::vector<P2>;

// True if the closed ring samples a smooth convex curve: at least 12 vertices, every turn
// below 20 degrees and of one sign, neighbouring edges within a factor 1.5, every edge below
// 5 % of the ring's extent (a user's polygon with few long edges stays a polygon).
bool smooth_closed(const Ring& r) {
  const std::size_t n = r.size();
  if (n < 12)
    return false;
  P2 lo = r[0], hi = r[0];
  for (const auto& v : r)
    for (int d = 0; d < 2; ++d) {
      lo[d] = std::min(lo[d], v[d]);
      hi[d] = std::max(hi[d], v[d]);
    }
  const double extent = std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
  const double cos_max_turn = std::cos(0.35);
  int sign = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const P2& a = r[(i + n - 1) % n];
    const P2& b = r[i];
    const P2& c = r[(i + 1) % n];
    const double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - b[0], vy = c[1] - b[1];
    const double l1 = std::hypot(ux, uy), l2 = std::hypot(vx, vy);
    if (!(l1 > 0 && l2 > 0) || std::max(l1, l2) > 0.05 * extent ||
        std::max(l1, l2) > 1.5 * std::min(l1, l2))
      return false;
    if ((ux * vx + uy * vy) / (l1 * l2) < cos_max_turn)
      return false;
    const double cross = ux * vy - uy * vx;
    const int s = cross > 0 ? 1 : (cross < 0 ? -1 : 0);
    if (s != 0) {
      if (sign != 0 && s != sign)
        return false;
      sign = s;
    }
  }
  return true;
}

Ring counter_clockwise(const Ring& r) {
  double twice_area = 0; // shoelace, > 0 for counter-clockwise
  for (std::size_t i = 0; i < r.size(); ++i) {
    const auto& a = r[i];
    const auto& b = r[(i + 1) % r.size()];
    twice_area += a[0] * b[1] - b[0] * a[1];
  }
  return twice_area >= 0 ? r : Ring(r.rbegin(), r.rend());
}

struct Builder {
  std::map<P2, int> rings_of_vertex; // how many rings carry each vertex (shared: > 1)

  void count(const Ring& r) {
    for (const auto& v : r)
      ++rings_of_vertex[v];
  }
  bool shares_vertex(const Ring& r) const {
    for (const auto& v : r)
      if (rings_of_vertex.at(v) > 1)
        return true;
    return false;
  }
  // Splines only for body rings: a periodic spline inclusion fragmented with the body was
  // seen to leave overlapping surfaces (mesh area above the outline's), so interfaces stay
  // polylines.
  bool splines = true;
  int add_loop(const Ring& given) const {
    // Every ring counter-clockwise. Boost.Geometry's outlines are clockwise; OCC took a
    // clockwise outer ring with its holes as a surface whose holes added area, and its
    // fragment with the inclusions then returned the body uncut (inclusions overlapping it).
    const Ring ring = counter_clockwise(given);
    std::vector<int> points;
    for (const auto& v : ring)
      points.push_back(gmsh::model::occ::addPoint(v[0], v[1], 0.0));
    if (splines && smooth_closed(ring) && !shares_vertex(ring)) {
      points.push_back(points.front()); // same first and last point: a periodic spline
      return gmsh::model::occ::addCurveLoop({gmsh::model::occ::addSpline(points)});
    }
    std::vector<int> lines;
    for (std::size_t i = 0; i < points.size(); ++i)
      lines.push_back(gmsh::model::occ::addLine(points[i], points[(i + 1) % points.size()]));
    return gmsh::model::occ::addCurveLoop(lines);
  }
  std::vector<std::pair<int, int>> add_polygons(const std::vector<Polygon>& polygons) const {
    std::vector<std::pair<int, int>> surfaces;
    for (const auto& p : polygons) {
      std::vector<int> loops{add_loop(p.outer)};
      for (const auto& hole : p.holes)
        loops.push_back(add_loop(hole));
      surfaces.emplace_back(2, gmsh::model::occ::addPlaneSurface(loops));
    }
    return surfaces;
  }
};

void check_rings(const std::vector<Polygon>& polygons) {
  for (const auto& p : polygons) {
    if (p.outer.size() < 3)
      throw pm::ModelError("fem mesh: a polygon has fewer than 3 vertices");
    for (const auto& h : p.holes)
      if (h.size() < 3)
        throw pm::ModelError("fem mesh: a hole has fewer than 3 vertices");
  }
}

// The meshing itself (in the child). gmsh is a process-wide singleton.
void mesh_here(const MeshSpec& spec, double h, const std::string& msh_path) {
  gmsh::initialize();
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.NumThreads", 1);
  gmsh::model::add("specimen");
  Builder b;
  // With inclusions every ring stays a polyline, so the fragment meets only straight edges
  // (conservative: the uncut-body failure came from the ring orientation, see add_loop;
  // spline holes beside inclusions were not tested after that fix).
  b.splines = spec.inclusions.empty();
  for (const auto& p : spec.polygons) {
    b.count(p.outer);
    for (const auto& r : p.holes)
      b.count(r);
  }
  for (const auto& inc : spec.inclusions)
    for (const auto& p : inc) {
      b.count(p.outer);
      for (const auto& r : p.holes)
        b.count(r);
    }
  auto body = b.add_polygons(spec.polygons);
  std::vector<std::pair<int, int>> tools;
  b.splines = false;
  for (const auto& inc : spec.inclusions) {
    auto s = b.add_polygons(inc);
    tools.insert(tools.end(), s.begin(), s.end());
  }
  std::vector<std::pair<int, int>> all = body;
  if (!tools.empty()) {
    std::vector<std::vector<std::pair<int, int>>> out_map;
    gmsh::model::occ::fragment(body, tools, all, out_map);
  }
  gmsh::model::occ::synchronize();
  std::vector<int> tags;
  for (const auto& [d, t] : all)
    tags.push_back(t);
  gmsh::model::addPhysicalGroup(2, tags, 1);
  // The size comes from MeshSizeMax alone (not from points), with at least 16 elements on a
  // full turn of a curve, so a small hole is still resolved.
  // The all-quad subdivision halves every edge, so triangulate at 2 h.
  gmsh::option::setNumber("Mesh.MeshSizeMax", 2.0 * h);
  gmsh::option::setNumber("Mesh.MeshSizeMin", 0.0);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 16);
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 1);
  // Frontal-Delaunay triangles, recombined by Blossom, then the all-quad subdivision. gmsh
  // 4.8.4's "Frontal-Delaunay for quads" (algorithm 8) segfaults in backgroundMesh::getAngle
  // (a null background mesh) on every outline, even a rectangle, so it is not used.
  gmsh::option::setNumber("Mesh.Algorithm", 6);
  gmsh::option::setNumber("Mesh.RecombineAll", 1);
  gmsh::option::setNumber("Mesh.RecombinationAlgorithm", 1); // Blossom
  gmsh::option::setNumber("Mesh.SubdivisionAlgorithm", 1);   // all quadrilaterals
  gmsh::option::setNumber("Mesh.MshFileVersion", 2.2);
  gmsh::model::mesh::generate(2);
  // Nodes that coincide on an interface (an inclusion's outline met by the body's mesh)
  // become one, so the phases share their interface nodes.
  gmsh::model::mesh::removeDuplicateNodes();
  gmsh::write(msh_path);
  gmsh::finalize();
}

std::string describe(const MeshSpec& spec) {
  std::size_t rings = 0, vertices = 0;
  auto add = [&](const std::vector<Polygon>& ps) {
    for (const auto& p : ps) {
      rings += 1 + p.holes.size();
      vertices += p.outer.size();
      for (const auto& r : p.holes)
        vertices += r.size();
    }
  };
  add(spec.polygons);
  for (const auto& inc : spec.inclusions)
    add(inc);
  return std::to_string(spec.polygons.size()) + " polygon(s), " +
         std::to_string(spec.inclusions.size()) + " inclusion outline(s), " +
         std::to_string(rings) + " rings, " + std::to_string(vertices) + " vertices";
}

} // namespace

void mesh_polygons(const MeshSpec& spec, double h, const std::string& msh_path) {
  if (spec.polygons.empty())
    throw pm::ModelError("fem mesh: no polygons to mesh");
  if (!(h > 0) || !std::isfinite(h))
    throw pm::ModelError("fem mesh: the element size h must be positive");
  check_rings(spec.polygons);
  for (const auto& inc : spec.inclusions)
    check_rings(inc);
  int fds[2];
  if (::pipe(fds) != 0)
    throw pm::OutputError(std::string("fem mesh: pipe: ") + std::strerror(errno));
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw pm::OutputError(std::string("fem mesh: fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // gmsh and its Blossom code print on stdout; keep the caller's streams clean.
    ::close(fds[0]);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      ::dup2(null, 1);
      ::dup2(null, 2);
    }
    std::string msg;
    int code = 0;
    try {
      mesh_here(spec, h, msh_path);
    } catch (const std::exception& e) {
      msg = e.what();
      code = 3;
    } catch (...) {
      std::string last;
      try {
        gmsh::logger::getLastError(last);
      } catch (...) {
      }
      msg = last.empty() ? "unknown gmsh error" : last;
      code = 3;
    }
    if (!msg.empty() && ::write(fds[1], msg.data(), msg.size()) < 0)
      code = 4;
    ::_exit(code); // no destructors or atexit handlers of the parent's state
  }
  ::close(fds[1]);
  std::string msg;
  char buf[512];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n > 0)
      msg.append(buf, std::size_t(n));
    else if (n == 0 || errno != EINTR)
      break;
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throw pm::ModelError("fem mesh: gmsh crashed (signal " + std::to_string(WTERMSIG(status)) +
                         ", " + strsignal(WTERMSIG(status)) + ") meshing the specimen outline (" +
                         describe(spec) + ") at element size " + std::to_string(h) +
                         " m; a different --mesh-size may avoid it");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw pm::ModelError("fem mesh: gmsh failed meshing the specimen outline (" + describe(spec) +
                         "): " + (msg.empty() ? "no message" : msg));
}

} // namespace fem::detail
