// 2-D polygons with holes, and the interfaces of inclusions, meshed into quadrilaterals by
// gmsh (its C++ API, OpenCASCADE kernel) in a forked child: the result is a .msh file GridIn
// reads.
#pragma once

#include <string>

#include "fem_reference/problem.hpp"

namespace fem::detail {

// Writes an all-quad mesh of spec.polygons, conforming to spec.inclusions, with quadrilaterals
// of size about h [m], to msh_path (MSH 2.2). gmsh runs in a forked child process; throws
// pm::ModelError if it fails or crashes (the signal is named), never lets a crash through.
void mesh_polygons(const MeshSpec& spec, double h, const std::string& msh_path);

} // namespace fem::detail
