// 2-D polygons with holes, and the interfaces of inclusions, meshed into quadrilaterals by
// gmsh (its C++ API, OpenCASCADE kernel): the result is a .msh file GridIn reads.
#pragma once

#include <string>

#include "fem_reference/problem.hpp"

namespace fem::detail {

// Writes an all-quad mesh of spec.polygons, conforming to spec.inclusions, with element size
// about spec.h, to msh_path (MSH 2.2). Throws pm::ModelError if gmsh fails.
void mesh_polygons(const MeshSpec& spec, const std::string& msh_path);

} // namespace fem::detail
