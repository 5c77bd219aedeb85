// The deal.II side of ElasticModel: one class per dimension, its members defined in the
// focused translation units mesh.cpp, setup.cpp, assembly.cpp, static_solve.cpp, dynamics.cpp,
// point_values.cpp and vtu_output.cpp, each instantiated for dim = 2 and 3.
#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_tools_cache.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "fem_reference/elastic_model.hpp"

namespace fem::detail {

using dealii::types::global_dof_index;

// Stiffness of one material id, reduced to the model's dimension.
template <int dim> struct CellMaterial {
  dealii::SymmetricTensor<4, dim> C; // [Pa]
  std::array<double, 3> zz_row{}; // sigma_zz = zz_row . (eps_xx, eps_yy, 2 eps_xy) (plane strain)
  double density = 0;             // [kg/m^3]
};

// A point located in the mesh: the cell's DoFs with their shape values and gradients there.
template <int dim> struct PointData {
  std::vector<global_dof_index> dofs;
  std::vector<unsigned> component;              // of each local DoF
  std::vector<double> value;                    // phi_i(x)
  std::vector<dealii::Tensor<1, dim>> gradient; // grad phi_i(x) [1/m]
  unsigned material = 0;
};

template <int dim> class Model final : public ElasticModel {
public:
  Model(const Problem& problem, const Discretisation& disc);

  const MeshStats& mesh_stats() const override { return stats_; }
  const std::vector<std::string>& group_names() const override { return group_names_; }
  SolveStats solve_static(const StaticOptions& options) override;
  DynamicResult run_dynamic(const DynamicOptions& options) override;
  Vector displacement(const Point& x) const override;
  Voigt stress(const Point& x) const override;
  std::vector<Reaction> reactions() const override;
  double l2_error(const VectorField& exact, double t) const override;
  double l2_norm(const VectorField& exact, double t) const override;
  double strain_energy() const override;
  void write_vtu(const std::string& path, double t) const override;

  // Parts used by the bench (assembly timing) and by the members below.
  void assemble_stiffness();                                      // assembly.cpp: K
  void assemble_loads(double t, dealii::Vector<double>& f) const; // assembly.cpp: f_ext(t)
  std::vector<double> lumped_mass() const;                        // assembly.cpp: diag M [kg]

private:
  // mesh.cpp
  void make_mesh();
  // setup.cpp
  void set_materials();
  void setup_dofs();
  void select_groups();
  // point_values.cpp
  PointData<dim> locate(const Point& x) const;
  Vector value_at(const PointData<dim>& pd, const dealii::Vector<double>& u) const;
  Voigt stress_at(const PointData<dim>& pd, const dealii::Vector<double>& u) const;
  Voigt stress_from_strain(const dealii::SymmetricTensor<2, dim>& eps, unsigned material) const;
  // The constrained DoFs at time t: DoF -> prescribed displacement [m].
  std::vector<std::pair<global_dof_index, double>> prescribed(double t) const;
  std::vector<Vector> group_resultants(const dealii::Vector<double>& r) const;
  // static_solve.cpp: single-DoF pins for the rigid modes bv leaves free; returns their count.
  unsigned pin_rigid_modes(std::map<global_dof_index, double>& bv) const;

  Problem problem_;
  Discretisation disc_;
  dealii::Triangulation<dim> tria_;
  unsigned coarse_levels_ = 0; // refinements that replace a finer gmsh mesh (make_mesh)
  std::unique_ptr<dealii::MappingQ<dim>> mapping_;
  std::unique_ptr<dealii::FESystem<dim>> fe_;
  dealii::DoFHandler<dim> dof_;
  std::vector<CellMaterial<dim>> materials_;
  std::vector<dealii::Point<dim>> support_; // support point of each DoF
  std::vector<unsigned> dof_component_;     // component of each DoF
  std::vector<std::string> group_names_;
  std::vector<std::vector<global_dof_index>> group_dofs_; // sorted, every component
  // Boundary faces of each group (for loads): (cell index in active order, face number).
  std::vector<std::vector<std::pair<unsigned, unsigned>>> group_faces_;
  // Constrained DoFs (sorted) with the Dirichlet condition that sets them.
  std::vector<std::pair<global_dof_index, unsigned>> constrained_;
  dealii::SparsityPattern sparsity_;
  dealii::SparseMatrix<double> K_; // unconstrained stiffness [N/m]
  dealii::Vector<double> u_;       // current displacement [m]
  dealii::Vector<double> f_;       // the external load u_ balances [N]
  dealii::Vector<double> inertia_; // M a (+ damping) of the current state [N] (dynamics)
  mutable std::unique_ptr<dealii::GridTools::Cache<dim>> cache_;
  MeshStats stats_;
  bool stiffness_ready_ = false;
};

// MPI must be up before any Trilinos object exists; a serial program initialises it here once.
void ensure_mpi();

} // namespace fem::detail
