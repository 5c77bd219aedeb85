// The linear-elastic FEM model of one Problem: static solve, explicit elastodynamics, point
// values, reactions and VTU output. deal.II stays behind this interface (detail/model.hpp).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fem_reference/problem.hpp"

namespace fem {

struct MeshStats {
  int dim = 2;
  unsigned degree = 1;
  std::size_t cells = 0, vertices = 0, dofs = 0;
  std::size_t constrained_dofs = 0;
  double h_min = 0, h_max = 0;          // smallest / largest cell diameter [m]
  unsigned mesher_levels = 0;           // gmsh meshed at 2^levels h, refined globally (MeshSpec)
  std::vector<std::size_t> group_faces; // faces (or nodes) selected per group, in order
};

struct StaticOptions {
  enum class Solver { Auto, Iterative, Direct };
  Solver solver = Solver::Auto; // Auto: direct up to direct_max_dofs, else CG + AMG
  std::size_t direct_max_dofs = 20000;
  double relative_tolerance = 1e-10; // CG stops at |r| <= tol |f| (f: the constrained rhs)
  unsigned max_iterations = 5000;
  double amg_threshold = 0.0; // ML aggregation threshold (drop tolerance of weak couplings);
                              // 0 measured fastest on 2-D and 3-D boxes (doc/fem.md)
  double time = 0;            // [s] boundary data are evaluated at this time
};

struct SolveStats {
  std::string solver; // "direct (UMFPACK)" or "CG + AMG (Trilinos ML)"
  unsigned iterations = 0;
  double residual = 0; // final |K u - f| on the free DoFs [N]
  unsigned pinned = 0; // DoFs pinned (u = 0) to remove rigid modes the conditions leave free
  double setup_s = 0, assembly_s = 0, preconditioner_s = 0, solve_s = 0; // wall [s]
};

// Resultant of the support (and applied) forces on a group's nodes [N]: sum over the
// group's DoFs of (K u - f_ext), i.e. what the supports exert on the body.
struct Reaction {
  std::string group;
  Vector force{0, 0, 0};
};

struct DynamicOptions {
  double end_time = 0;             // [s]
  double safety = 0.9;             // dt = safety x 2 / omega_max
  std::optional<double> dt;        // explicit step [s]; rejected above the bound
  double sample_interval = 0;      // probe / energy rows [s]; 0: every step
  std::vector<Point> probes;       // probe points [m]
  double rayleigh_mass = 0;        // alpha [1/s] of C = alpha M + beta K (0: undamped)
  double rayleigh_stiffness = 0;   // beta [s]
  unsigned power_iterations = 100; // for the largest eigenvalue of M^-1 K
  std::vector<double> frame_times; // on_frame is called at the first step past each
  std::function<void(double t, unsigned frame)> on_frame;
  std::function<void(double t, double end_time)> on_progress; // about every 1 % of the run
};

struct ProbeSample {
  Vector u{0, 0, 0}, v{0, 0, 0}; // [m], [m/s]
  Voigt stress{};                // [Pa]
};

struct DynamicResult {
  double dt = 0, dt_bound = 0; // [s]; dt_bound = 2 / omega_max
  double omega_max = 0;        // [1/s], power iteration (x 1.01 margin)
  unsigned long steps = 0;
  double wall_s = 0, dof_updates_per_s = 0;     // the step loop only
  std::vector<double> time;                     // [s] per sample
  std::vector<std::vector<ProbeSample>> probes; // [sample][probe]
  std::vector<std::vector<Vector>> reactions;   // [sample][group] [N]
  std::vector<double> kinetic, strain, work;    // [J] per sample; work: supports + loads
};

class ElasticModel {
public:
  virtual ~ElasticModel() = default;
  virtual const MeshStats& mesh_stats() const = 0;
  virtual const std::vector<std::string>& group_names() const = 0;

  virtual SolveStats solve_static(const StaticOptions& options) = 0;
  virtual DynamicResult run_dynamic(const DynamicOptions& options) = 0;

  // The current solution (after solve_static, or the last state of run_dynamic). Throws
  // pm::ModelError for a point outside the mesh.
  virtual Vector displacement(const Point& x) const = 0;
  virtual Voigt stress(const Point& x) const = 0; // 2-D plane stress: zz = 0
  virtual std::vector<Reaction> reactions() const = 0;
  // ||u_h - u||_L2 over the body [m * m^(dim/2)] with a Gauss rule of degree + 2 points.
  virtual double l2_error(const VectorField& exact, double t) const = 0;
  virtual double l2_norm(const VectorField& exact, double t) const = 0;
  // Strain energy 1/2 u.K u [J] (2-D: of the given thickness).
  virtual double strain_energy() const = 0;

  // displacement, stress (cell averages) and material id; t and step go into the file.
  virtual void write_vtu(const std::string& path, double t) const = 0;
};

// Builds the mesh, the finite element space and the group selections. Throws pm::ModelError
// for an inconsistent problem (unknown group, empty group, bad material, bad degree).
std::unique_ptr<ElasticModel> make_model(const Problem& problem, const Discretisation& disc);

// Upper bound on the threads deal.II's task-based loops (assembly, matrix-vector) use.
void set_thread_limit(unsigned n);

} // namespace fem
