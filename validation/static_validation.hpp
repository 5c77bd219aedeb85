// `pmfrag validate static`: PM against the linear-elastic FEM on the user's own specimen at
// small strain (doc/validation.md).
//
// The case's specimen, phases, bonds and groups, built once by the engine (pm::build_model)
// and once by the FEM case adapter (fem::case_problem: the same outline, one material per
// phase with the bridge's Cauchy-Born constants of its own bond type, the same group regions).
// The loads become static ones:
//   * a [[boundary]] velocity (or acceleration) gives the displacement direction of its
//     group, d = integral of v over [0, end_time] (if that is zero, v at its largest |v|); a
//     fixed support or a zero component is u = 0;
//   * a force [[boundary]] gives F at end_time (if zero, at its largest |F|);
// then every load is multiplied by one factor s so that the nominal strain is `strain`. The
// nominal strain of a load set is the largest over pairs of loaded groups (a, b) of
// |u_a - u_b| / |X_a - X_b| (group means of the FEM displacement at the PM sites and of the
// sites' positions; one group alone: its largest |u_i - u_a| / |X_i - X_a|), measured on the
// FEM solution of the unscaled loads, which is linear, so the FEM result is scaled by s.
// PM: Newton statics on the real bond laws (static_equilibrium.hpp) with the scaled
// displacements and the forces spread equally over the group's particles (as the engine does).
//
// Compared at the particle sites:
//   d_i = u_pm,i - u_fem,i, after removing by least squares the rigid motion the loads leave
//         free (both solvers pin it differently);
//   L2  = sqrt(sum |d_i|^2 / sum |u_fem,i|^2),   max = max |d_i| / max |u_fem,i|,
// over every site and over the sites farther than the boundary layer from the specimen's
// boundary (outline and holes; 3-D: the shape's bounding box and the voids);
// the reactions of every support group (sum of the supports' forces, PM: on the group's
// particles; FEM: on the group's DoFs), component by component;
// for a rectangular plate with one round central hole loaded along an axis, the stress
// concentration K_tn = sigma_max / sigma_net (sigma_net = F / ((W - d) t), F the mean grip
// reaction) of PM and FEM against the finite-width solution of Howland (Peterson's fit,
// howland_ktn; Heywood's simpler 2 + (1 - d/W)^3 is reported beside it; doc/validation.md).
// sigma_max: the normal stress along the load at the hole's edge on the ligament, from a
// least-squares fit of c0 + c1 (a/r)^2 + c2 (a/r)^4 (the form of Kirsch's solution) to the site
// stresses on the ligament from the boundary layer (a + layer; the lattice's surface rows are
// softer than the continuum) to a + max(a/2, layer + 10 r0), evaluated at the edge: r = a for the
// FEM, r = a_PM for PM, the lattice's own edge midway between the first kept site and the removed
// one before it (a + ~r0/2; the PM's d/W and sigma_net use it too); PM site stress: the virial of
// the site's bonds over its volume,
//   sigma_i = (1 / (2 V)) sum_j T_ij r_ij n_ij n_ij^T,   V = site area x thickness (2-D),
// the FEM's at the same sites.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "pm/case/case_file.hpp"
#include "validation/report_record.hpp"

namespace validation {

struct StaticValidationOptions {
  std::string out_dir;              // empty: write nothing
  int threads = 0;                  // engine threads and deal.II's limit; 0: the defaults
  double strain = 1e-4;             // nominal strain of the scaled loads
  double boundary_layer_r0 = 5;     // [r0] sites closer to the boundary count in "all" only
  double l2_tolerance = 0.02;       // relative L2 beyond the boundary layer
  double max_tolerance = 0.05;      // relative max beyond the boundary layer
  double reaction_tolerance = 0.02; // per group and component, PM vs FEM
  double kt_tolerance = 0.03;       // K_tn vs Howland (finite width) and PM vs FEM
  // Q2 at h = 2 r0 costs the DoFs of Q1 at h = r0 and resolves a hole's stress concentration
  // 4x better (plate_hole_hex: K_tn 0.25 % from Howland's against 1.1 %).
  double fem_mesh_size = 0;      // FEM element size [m]; 0: 2 r0
  unsigned fem_degree = 2;       // FEM order
  double fem_modulus_factor = 1; // multiplies every FEM modulus: a deliberate mismatch
};

struct SiteError {
  double l2 = 0, max = 0; // relative, see above
  std::size_t points = 0;
};

struct GroupReaction {
  std::string group;
  bool support = true;               // false: a force load (then pm = fem = the applied force)
  std::array<bool, 3> components{};  // prescribed (support) or loaded components
  std::array<double, 3> pm{}, fem{}; // [N]
};

struct HoleConcentration {
  bool heywood = false;              // the geometry is a plate with a central round hole
  std::string reason;                // why not, when heywood is false
  int axis = 1;                      // load axis
  double W = 0, d = 0, a = 0, t = 0; // width across the load, hole diameter, radius, thickness
  double F_pm = 0, F_fem = 0;        // mean grip reactions along the load [N]
  double sigma_net_pm = 0, sigma_net_fem = 0; // [Pa]
  double kt_pm = 0, kt_fem = 0;               // K_tn measured
  double kt_heywood = 0, kt_howland = 0;      // Heywood; Peterson's fit of Howland's solution
  double a_pm = 0, r_first = 0; // the lattice's hole edge on the ligament; first kept site [m]
  double kt_heywood_pm = 0, kt_howland_pm = 0; // Heywood at the lattice's d/W = 2 a_pm / W
  double fit_lo = 0, fit_hi = 0;               // ligament fit range [m] from the hole centre
  double edge_site_pm = 0, edge_site_fem = 0;  // stress at the site nearest the edge [Pa]
  std::size_t ligament_sites = 0;
  std::vector<double> r, s_pm, s_fem; // ligament sites: distance from the hole centre [m],
                                      // stress along the load [Pa]
};

struct StaticValidationResult {
  int dim = 2;
  std::size_t particles = 0, bonds = 0, fem_cells = 0, fem_dofs = 0;
  double scale = 0, strain = 0;                   // s and the nominal strain reached
  double boundary_layer = 0;                      // [m]
  std::vector<double> X, u_pm, u_fem;             // dof dim * i + c [m]
  std::vector<double> wall;                       // per site: distance to the boundary [m]
  std::vector<std::array<double, 6>> s_pm, s_fem; // site stress, Voigt xx yy zz yz xz xy [Pa]
  SiteError all, interior;
  std::vector<GroupReaction> reactions;
  std::optional<HoleConcentration> hole;
  int newton_iterations = 0, free_rigid_modes = 0;
  std::string pm_solver, fem_solver;
  std::vector<std::string> material_notes;
  double pm_wall_s = 0, fem_wall_s = 0, total_wall_s = 0;
  ReportRecord record;
};

// Heywood's net-section factor of a finite-width plate with a central circular hole.
double heywood_ktn(double d_over_w);
// Peterson's fit of Howland's series solution (Pilkey, Peterson's SCF, chart 4.1).
double howland_ktn(double d_over_w);

// Throws pm::CaseError (no static load, contact-only phases), pm::ModelError (mesh, groups),
// pm::InstabilityError (Newton).
StaticValidationResult run_static_validation(const pm::CaseFile& cf,
                                             const StaticValidationOptions& options,
                                             std::ostream& log);

} // namespace validation
