// Model<dim>::solve_static: K u = f with the prescribed DoFs eliminated (rows and columns),
// by UMFPACK for small systems or CG preconditioned by Trilinos ML AMG whose near-null space
// is the rigid-body modes (dim translations and dim(dim-1)/2 rotations about the centroid).
#include <deal.II/lac/precondition.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/numerics/matrix_tools.h>

#include <Epetra_MultiVector.h>
#include <Teuchos_ParameterList.hpp>
#include <mpi.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>

#include "fem_reference/detail/model.hpp"
#include "pm/errors.hpp"

namespace fem::detail {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Rank of a small dense matrix (rows of length m) by Gaussian elimination with pivoting.
unsigned rank(std::vector<std::vector<double>> a, unsigned m) {
  unsigned r = 0;
  double scale = 0;
  for (const auto& row : a)
    for (double x : row)
      scale = std::max(scale, std::abs(x));
  const double tol = 1e-9 * std::max(scale, 1e-300);
  for (unsigned col = 0; col < m && r < a.size(); ++col) {
    std::size_t best = r;
    for (std::size_t i = r; i < a.size(); ++i)
      if (std::abs(a[i][col]) > std::abs(a[best][col]))
        best = i;
    if (std::abs(a[best][col]) <= tol)
      continue;
    std::swap(a[r], a[best]);
    for (std::size_t i = r + 1; i < a.size(); ++i) {
      const double f = a[i][col] / a[r][col];
      for (unsigned k = col; k < m; ++k)
        a[i][k] -= f * a[r][k];
    }
    ++r;
  }
  return r;
}

void finalize_mpi() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized)
    MPI_Finalize();
}

} // namespace

// The rigid-body modes at a DoF of component k at r from the centroid: translations, then
// rotations (2-D: (-y, x); 3-D: about z, x, y), as given to ML.
template <int dim> std::array<double, 6> rigid_modes(unsigned k, const dealii::Tensor<1, dim>& r) {
  std::array<double, 6> v{};
  v[k] = 1.0;
  if constexpr (dim == 2) {
    v[2] = k == 0 ? -r[1] : r[0];
  } else {
    const double rz[3] = {-r[1], r[0], 0}, rx[3] = {0, -r[2], r[1]}, ry[3] = {r[2], 0, -r[0]};
    v[3] = rz[k];
    v[4] = rx[k];
    v[5] = ry[k];
  }
  return v;
}

// Rigid-body modes the prescribed DoFs leave free (a specimen pulled along x only) are removed
// by pinning single DoFs (u = 0) at the node nearest the centroid and at the nodes farthest
// from it, each only if it raises the rank of the modes restricted to the held DoFs. With
// balanced loads the pins carry no force. Returns the number of pins added to bv.
template <int dim>
unsigned Model<dim>::pin_rigid_modes(std::map<global_dof_index, double>& bv) const {
  const auto n = dof_.n_dofs();
  const unsigned n_modes = dim == 2 ? 3 : 6;
  dealii::Point<dim> c;
  for (const auto& p : support_)
    c += p;
  c /= static_cast<double>(n);
  std::vector<std::vector<double>> held;
  auto add_row = [&](global_dof_index i) {
    const auto m = rigid_modes<dim>(dof_component_[i], support_[i] - c);
    held.emplace_back(m.begin(), m.begin() + n_modes);
  };
  for (const auto& [i, v] : bv)
    add_row(i);
  unsigned r = rank(held, n_modes);
  if (r == n_modes)
    return 0;
  auto farthest = [&](auto&& score) {
    global_dof_index best = 0;
    double smax = -1e300;
    for (global_dof_index i = 0; i < n; ++i)
      if (dof_component_[i] == 0 && score(support_[i]) > smax) {
        smax = score(support_[i]);
        best = i;
      }
    return best;
  };
  std::vector<global_dof_index> nodes;
  nodes.push_back(farthest([&](const dealii::Point<dim>& p) { return -p.distance(c); }));
  nodes.push_back(farthest([&](const dealii::Point<dim>& p) { return p.distance(c); }));
  const auto far = support_[nodes[1]];
  nodes.push_back(farthest(
      [&](const dealii::Point<dim>& p) { return std::min(p.distance(c), p.distance(far)); }));
  unsigned pins = 0;
  for (const auto node : nodes)
    for (unsigned k = 0; k < dim && r < n_modes; ++k) {
      const global_dof_index i = node + k; // a node's components are consecutive DoFs
      if (i >= n || bv.count(i) || dof_component_[i] != k ||
          support_[i].distance(support_[node]) > 0)
        continue;
      add_row(i);
      const unsigned r1 = rank(held, n_modes);
      if (r1 > r) {
        bv.emplace(i, 0.0);
        r = r1;
        ++pins;
      } else {
        held.pop_back();
      }
    }
  if (r < n_modes)
    throw pm::ModelError("fem static: the prescribed displacements leave a rigid-body motion free");
  return pins;
}

void ensure_mpi() {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized)
    return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
  std::atexit(finalize_mpi);
}

template <int dim> SolveStats Model<dim>::solve_static(const StaticOptions& options) {
  SolveStats stats;
  auto t0 = std::chrono::steady_clock::now();
  if (!stiffness_ready_) {
    assemble_stiffness();
  }
  assemble_loads(options.time, f_);
  stats.assembly_s = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  const auto n = dof_.n_dofs();
  std::map<global_dof_index, double> bv;
  for (const auto& [i, v] : prescribed(options.time))
    bv.emplace(i, v);
  stats.pinned = pin_rigid_modes(bv);
  dealii::SparseMatrix<double> A(sparsity_);
  A.copy_from(K_);
  dealii::Vector<double> rhs(f_), x(n);
  for (const auto& [i, v] : bv)
    x[i] = v;
  dealii::MatrixTools::apply_boundary_values(bv, A, x, rhs, true);
  stats.setup_s = seconds_since(t0);

  const bool direct =
      options.solver == StaticOptions::Solver::Direct ||
      (options.solver == StaticOptions::Solver::Auto && n <= options.direct_max_dofs);
  if (direct) {
    stats.solver = "direct (UMFPACK)";
    t0 = std::chrono::steady_clock::now();
    dealii::SparseDirectUMFPACK lu;
    lu.initialize(A);
    stats.preconditioner_s = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    lu.vmult(x, rhs);
    stats.solve_s = seconds_since(t0);
  } else {
    stats.solver = "CG + AMG (Trilinos ML)";
    ensure_mpi();
    t0 = std::chrono::steady_clock::now();
    dealii::TrilinosWrappers::SparseMatrix At;
    At.reinit(A);
    // Rigid-body modes at the DoF support points, about the centroid (better conditioned).
    dealii::Point<dim> c;
    for (const auto& p : support_)
      c += p;
    c /= static_cast<double>(n);
    const int n_modes = dim == 2 ? 3 : 6;
    Epetra_MultiVector modes(At.trilinos_matrix().RowMap(), n_modes);
    for (global_dof_index i = 0; i < n; ++i) {
      const unsigned k = dof_component_[i];
      const auto r = support_[i] - c;
      modes[k][i] = 1.0;
      if constexpr (dim == 2) {
        modes[2][i] = k == 0 ? -r[1] : r[0];
      } else {
        // rotations about z, x, y: (-y, x, 0), (0, -z, y), (z, 0, -x)
        const double rz[3] = {-r[1], r[0], 0}, rx[3] = {0, -r[2], r[1]}, ry[3] = {r[2], 0, -r[0]};
        modes[3][i] = rz[k];
        modes[4][i] = rx[k];
        modes[5][i] = ry[k];
      }
    }
    dealii::TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic = true;
    data.higher_order_elements = disc_.degree > 1;
    data.smoother_sweeps = 2;
    data.aggregation_threshold = options.amg_threshold;
    data.constant_modes.assign(dim, std::vector<bool>(n, false));
    for (global_dof_index i = 0; i < n; ++i)
      data.constant_modes[dof_component_[i]][i] = true;
    Teuchos::ParameterList list;
    std::unique_ptr<Epetra_MultiVector> translations;
    data.set_parameters(list, translations, At);
    list.set("null space: type", "pre-computed");
    list.set("null space: dimension", n_modes);
    list.set("null space: vectors", modes.Values());
    dealii::TrilinosWrappers::PreconditionAMG amg;
    amg.initialize(At, list);
    stats.preconditioner_s = seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    dealii::SolverControl control(options.max_iterations,
                                  options.relative_tolerance * std::max(rhs.l2_norm(), 1e-300));
    dealii::SolverCG<dealii::Vector<double>> cg(control);
    try {
      cg.solve(A, x, rhs, amg);
    } catch (const dealii::SolverControl::NoConvergence& e) {
      throw pm::ModelError("fem static: CG did not converge in " + std::to_string(e.last_step) +
                           " iterations (residual " + std::to_string(e.last_residual) + ")");
    }
    stats.iterations = control.last_step();
    stats.solve_s = seconds_since(t0);
  }
  u_ = x;
  inertia_ = 0;
  // Residual of the free rows of the unconstrained system (the constrained rows are the
  // reactions).
  dealii::Vector<double> r(n);
  K_.vmult(r, u_);
  r -= f_;
  for (const auto& [i, v] : bv)
    r[i] = 0;
  stats.residual = r.l2_norm();
  return stats;
}

template unsigned Model<2>::pin_rigid_modes(std::map<global_dof_index, double>&) const;
template unsigned Model<3>::pin_rigid_modes(std::map<global_dof_index, double>&) const;
template SolveStats Model<2>::solve_static(const StaticOptions&);
template SolveStats Model<3>::solve_static(const StaticOptions&);

} // namespace fem::detail
