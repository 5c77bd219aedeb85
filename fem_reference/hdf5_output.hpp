// The numbers a PM-vs-FEM comparison needs, in one HDF5 file beside the VTU:
//   /meta        attributes mode, case, format; dataset case_toml (the resolved case)
//   /mesh        attributes dim, degree, cells, vertices, dofs, constrained_dofs, h_min, h_max
//   /materials   names, notes (strings)
//   /solver      attributes (static: solver, iterations, residual, times [s];
//                dynamic: dt, dt_bound, omega_max, steps, wall_s, dof_updates_per_s)
//   /points      names, position (n x 3) [m], displacement (n x 3) [m], stress (n x 6) [Pa]
//   /reactions   groups, force (n_groups x 3) [N] at the end state
//   /series      time (n) [s], kinetic, strain, work (n) [J], reactions (n x n_groups x 3),
//                probe_u, probe_v (n x n_probes x 3), probe_stress (n x n_probes x 6)
// Stress in Voigt order xx, yy, zz, yz, xz, xy.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fem_reference/elastic_model.hpp"

namespace fem {

struct FemRecord {
  std::string mode; // "static" or "dynamic"
  std::string case_path, case_toml;
  MeshStats mesh;
  std::vector<std::string> material_names, material_notes;
  std::optional<SolveStats> solve;
  std::optional<DynamicResult> dynamic;
  std::vector<std::string> point_names;
  std::vector<Point> points;
  std::vector<Vector> point_displacement;
  std::vector<Voigt> point_stress;
  std::vector<Reaction> reactions;
};

// Throws pm::OutputError if the file cannot be written.
void write_fem_h5(const std::string& path, const FemRecord& record);

} // namespace fem
