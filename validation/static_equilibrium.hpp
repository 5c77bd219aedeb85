// Static equilibrium of a pm Model under prescribed displacements: the masked components of
// the particles of named groups are moved to u(X) (X: reference position), every other
// component is free, and Newton's method on the real bond forces (each bond class's own
// (p, q) law and rest length) finds positions where the free components carry no net force.
//
//   residual  R(u) = f_int(X + u) restricted to the free components          [N]
//   Newton    K_ff(u) du_f = R(u),  u_f += du_f
// with the bond tangent K (bridge/bond_tangent.hpp: K_b = k_t n n^T + (T/r)(I - n n^T)).
// Linear solves: Eigen SimplicialLDLT (sparse Cholesky, AMD ordering) up to direct_max_dofs
// free components, above that conjugate gradients with an incomplete-Cholesky preconditioner.
// Rigid modes the prescription leaves free (translations and rotations whose restriction to
// the prescribed components vanishes) are removed by pinning one component each (u = 0),
// chosen by pivoted QR of the free-mode basis, so K_ff is positive definite.
// Converged when |R|_2 <= rtol |f_p|_2 (f_p: the internal forces on the prescribed
// components, i.e. the reactions), or |R|_2 <= atol, or |R|_2 is at the round-off floor
// 4 eps_mach k r_rest sqrt(n_free) (a bond force is the difference of two terms of size up
// to k r_rest, k the stiffest class at rest; eps_mach = 2.2e-16), or it has stopped
// falling (less than halved by a step) below 1e-8 |f_p|_2: round-off stagnation.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pm/model.hpp"
#include "pm/vec.hpp"

namespace validation {

struct PrescribedDisplacement {
  std::string group;                                       // a group of the model
  std::uint8_t mask = 0;                                   // bit c: component c prescribed
  std::function<pm::Vec3(const pm::Vec3& X)> displacement; // [m]
};

struct StaticOptions {
  double rtol = 1e-10; // on |R| / |reactions|
  double atol = 0;     // [N]; 0: none
  int max_iterations = 25;
  std::size_t direct_max_dofs = 400000;  // 2-D: free components solved by sparse Cholesky
  std::size_t direct_max_dofs_3d = 6000; // 3-D (fill-in grows much faster); above: CG
  double cg_tolerance = 1e-12;           // relative, for the CG path
  bool pin_rigid_modes = true;
  // Applied loads per dof (dim * i + c) [N], added to the bond forces; empty: none. The
  // convergence reference is then the larger of |reactions| and |loads|.
  std::vector<double> external_force;
  // Start of the free components per dof [m] (e.g. a linear solution); empty: zero. Shifted
  // per component so that the translation pins keep u = 0.
  std::vector<double> initial_u;
};

struct StaticResult {
  int dim = 2;
  std::vector<double> u;        // displacement, dof dim * i + c [m]
  std::vector<double> reaction; // force the supports exert, on prescribed and pinned dofs [N]
  std::vector<std::uint8_t> prescribed;   // per dof: 0 free, 1 prescribed, 2 pinned (rigid mode)
  int iterations = 0;                     // Newton steps taken
  std::vector<double> residual_history;   // |R|_2 before each step and after the last [N]
  double residual = 0, reaction_norm = 0; // final |R|_2, |f_p|_2 [N]
  double round_off_floor = 0;             // [N], see above
  double pinned_reaction = 0; // |reaction| on the pinned dofs [N] (0 if rigid modes are free)
  bool converged = false;
  int pinned = 0;
  std::string solver;         // "SimplicialLDLT" or "CG + IncompleteCholesky"
  long linear_iterations = 0; // CG iterations summed (0 for the direct path)
  double energy = 0;          // bond energy at the solution [J]
  double wall_s = 0;
  // Sum of the reactions of a group along component c [N].
  double group_reaction(const pm::Model& model, const std::string& group, int c) const;
};

// Throws pm::ModelError for an unknown group or an empty prescription, pm::Error
// (InstabilityError) when Newton does not converge or a factorisation fails.
StaticResult solve_static(const pm::Model& model, const pm::State& state,
                          const std::vector<PrescribedDisplacement>& prescribed,
                          const StaticOptions& options = {});

} // namespace validation
