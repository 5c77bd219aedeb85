// A pm case file as an FEM problem: the specimen's shapes (outline meshed by gmsh in 2-D, a
// box mesh cut to the shape in 3-D), one material per phase with the bridge's constants of
// that phase's own bond type, groups as region selectors, boundaries as prescribed
// displacements (the time integral of the case's velocities), initial velocities, probes.
#pragma once

#include <string>
#include <vector>

#include "fem_reference/problem.hpp"
#include "pm/case/case_file.hpp"

namespace fem {

struct CaseOptions {
  double mesh_size = 0;                       // element size [m]; 0: 2 r0
  PlaneModel plane = PlaneModel::PlaneStress; // 2-D reading of the hex lattice
};

struct CaseProblem {
  Problem problem;
  std::vector<std::string> material_names; // per material id: the phase
  std::vector<std::string> material_notes; // "rock: C11 = ... (bond type rock-rock)"
  std::vector<std::string> probe_names;    // point probes, in order
  std::vector<Point> probe_points;
  std::vector<std::string> group_probes; // group probes: report the group's reaction
  double end_time = 0;                   // [s]
  std::vector<double> frame_times;       // [s], dynamic VTU frames
  double series_interval = 0;            // [s]
  std::vector<std::string> ignored;      // what of the case the FEM does not use, and why
};

// Throws pm::ModelError if a phase has no bond type of its own, or a shape cannot be meshed.
CaseProblem case_problem(const pm::CaseFile& cf, const CaseOptions& options);

} // namespace fem
