// Model<dim> construction: mesh, materials per id, the vector Q_p space, DoF support points
// and the group selections (faces or nodes inside each group's region); make_model().
#include <deal.II/base/multithread_info.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <algorithm>
#include <limits>
#include <map>
#include <string>

#include "fem_reference/detail/model.hpp"
#include "fem_reference/material.hpp"
#include "pm/errors.hpp"

namespace fem::detail {
namespace {

// Voigt index of the symmetric pair (i, j): xx 0, yy 1, zz 2, yz 3, xz 4, xy 5.
constexpr unsigned voigt_index(unsigned i, unsigned j) {
  if (i == j)
    return i;
  return 6 - i - j; // (1,2) -> 3, (0,2) -> 4, (0,1) -> 5
}

template <int dim> Point to_fem(const dealii::Point<dim>& p) {
  Point x{0, 0, 0};
  for (int d = 0; d < dim; ++d)
    x[d] = p[d];
  return x;
}

} // namespace

template <int dim>
Model<dim>::Model(const Problem& problem, const Discretisation& disc)
    : problem_(problem), disc_(disc) {
  if (problem_.dim != dim)
    throw pm::ModelError("fem: problem dimension mismatch");
  if (disc_.degree < 1 || disc_.degree > 2)
    throw pm::ModelError("fem: element degree must be 1 or 2, got " + std::to_string(disc_.degree));
  if (dim == 2 && !(problem_.thickness > 0))
    throw pm::ModelError("fem: 2-D thickness must be > 0");
  make_mesh();
  set_materials();
  setup_dofs();
  select_groups();
}

template <int dim> void Model<dim>::set_materials() {
  if (problem_.materials.empty())
    throw pm::ModelError("fem: no materials given");
  materials_.clear();
  for (const Material& m : problem_.materials) {
    const VoigtMatrix C3 = voigt_stiffness(m);
    const VoigtMatrix D =
        (dim == 2 && problem_.plane == PlaneModel::PlaneStress) ? plane_stress(C3) : C3;
    CellMaterial<dim> cm;
    for (unsigned i = 0; i < dim; ++i)
      for (unsigned j = i; j < dim; ++j)
        for (unsigned k = 0; k < dim; ++k)
          for (unsigned l = k; l < dim; ++l)
            cm.C[i][j][k][l] = D[voigt_index(i, j)][voigt_index(k, l)];
    if (dim == 2 && problem_.plane == PlaneModel::PlaneStrain)
      cm.zz_row = {C3[2][0], C3[2][1], C3[2][5]};
    cm.density = m.density;
    materials_.push_back(cm);
  }
  for (const auto& cell : tria_.active_cell_iterators())
    if (cell->material_id() >= materials_.size())
      throw pm::ModelError("fem: a cell has material id " + std::to_string(cell->material_id()) +
                           " but only " + std::to_string(materials_.size()) +
                           " materials are given");
}

template <int dim> void Model<dim>::setup_dofs() {
  mapping_ = std::make_unique<dealii::MappingQ<dim>>(disc_.degree);
  fe_ = std::make_unique<dealii::FESystem<dim>>(dealii::FE_Q<dim>(disc_.degree), dim);
  dof_.reinit(tria_);
  // Default numbering keeps the dim components of a node consecutive, which ML's
  // aggregation ("PDE equations" = dim) relies on.
  dof_.distribute_dofs(*fe_);
  const auto n = dof_.n_dofs();
  support_.resize(n);
  dealii::DoFTools::map_dofs_to_support_points(*mapping_, dof_, support_);
  dof_component_.assign(n, 0);
  std::vector<global_dof_index> local(fe_->n_dofs_per_cell());
  for (const auto& cell : dof_.active_cell_iterators()) {
    cell->get_dof_indices(local);
    for (unsigned i = 0; i < local.size(); ++i)
      dof_component_[local[i]] = fe_->system_to_component_index(i).first;
  }
  dealii::DynamicSparsityPattern dsp(n, n);
  dealii::DoFTools::make_sparsity_pattern(dof_, dsp);
  sparsity_.copy_from(dsp);
  K_.reinit(sparsity_);
  u_.reinit(n);
  f_.reinit(n);
  inertia_.reinit(n);

  stats_.dim = dim;
  stats_.degree = disc_.degree;
  stats_.cells = tria_.n_active_cells();
  stats_.vertices = tria_.n_used_vertices();
  stats_.dofs = n;
  stats_.h_min = dealii::GridTools::minimal_cell_diameter(tria_);
  stats_.h_max = dealii::GridTools::maximal_cell_diameter(tria_);
}

template <int dim> void Model<dim>::select_groups() {
  const double tol = disc_.selection_tolerance * stats_.h_min;
  const auto n_groups = problem_.groups.size();
  group_names_.clear();
  group_dofs_.assign(n_groups, {});
  group_faces_.assign(n_groups, {});
  stats_.group_faces.assign(n_groups, 0);
  std::vector<global_dof_index> face_dofs(fe_->n_dofs_per_face());
  for (std::size_t g = 0; g < n_groups; ++g) {
    const Group& group = problem_.groups[g];
    if (!group.contains)
      throw pm::ModelError("fem: group '" + group.name + "' has no region");
    group_names_.push_back(group.name);
    std::vector<bool> mark(dof_.n_dofs(), false);
    std::size_t selected = 0;
    unsigned cell_index = 0;
    for (const auto& cell : dof_.active_cell_iterators()) {
      for (unsigned f = 0; f < cell->n_faces(); ++f) {
        const auto face = cell->face(f);
        const bool inside = group.contains(to_fem<dim>(face->center(true)), tol);
        if (group.select == Group::Select::Faces && inside) {
          face->get_dof_indices(face_dofs);
          for (auto i : face_dofs)
            mark[i] = true;
          ++selected;
        }
        if (inside && face->at_boundary())
          group_faces_[g].emplace_back(cell_index, f);
      }
      ++cell_index;
    }
    if (group.select == Group::Select::Nodes)
      for (global_dof_index i = 0; i < dof_.n_dofs(); ++i)
        if (group.contains(to_fem<dim>(support_[i]), tol)) {
          mark[i] = true;
          ++selected;
        }
    // A region narrower than the elements (a pin one particle wide between two face centres)
    // holds the nodes within half the largest element of it: a reach that shrinks with the
    // mesh, so the held set tends to the region's own.
    if (selected == 0 && group.select == Group::Select::Faces)
      for (global_dof_index i = 0; i < dof_.n_dofs(); ++i)
        if (group.contains(to_fem<dim>(support_[i]), 0.5 * stats_.h_max)) {
          mark[i] = true;
          ++selected;
        }
    for (global_dof_index i = 0; i < dof_.n_dofs(); ++i)
      if (mark[i])
        group_dofs_[g].push_back(i);
    if (group_dofs_[g].empty())
      throw pm::ModelError("fem: group '" + group.name + "' selects no face or node of the mesh");
    stats_.group_faces[g] = selected;
  }

  auto group_index = [&](const std::string& name) {
    const auto it = std::find(group_names_.begin(), group_names_.end(), name);
    if (it == group_names_.end())
      throw pm::ModelError("fem: unknown group '" + name + "'");
    return static_cast<std::size_t>(it - group_names_.begin());
  };
  std::map<global_dof_index, unsigned> owner;
  for (unsigned b = 0; b < problem_.dirichlet.size(); ++b) {
    const Dirichlet& bc = problem_.dirichlet[b];
    if (!bc.displacement)
      throw pm::ModelError("fem: boundary on '" + bc.group + "' has no data");
    for (auto i : group_dofs_[group_index(bc.group)]) {
      if (!bc.components[dof_component_[i]])
        continue;
      const auto [it, fresh] = owner.emplace(i, b);
      if (!fresh && it->second != b)
        throw pm::ModelError("fem: a node component of group '" + bc.group +
                             "' is also prescribed by the boundary on '" +
                             problem_.dirichlet[it->second].group + "'");
    }
  }
  constrained_.assign(owner.begin(), owner.end());
  stats_.constrained_dofs = constrained_.size();
  for (const Load& load : problem_.loads) {
    const auto g = group_index(load.group);
    if (problem_.groups[g].select == Group::Select::Nodes) {
      if (load.kind != Load::Kind::TotalForce)
        throw pm::ModelError("fem: the load on node group '" + load.group +
                             "' must be a total force");
      continue;
    }
    if (group_faces_[g].empty())
      throw pm::ModelError("fem: the load on group '" + load.group +
                           "' finds no boundary face in the group");
  }
  for (const InitialVelocity& iv : problem_.initial_velocities)
    group_index(iv.group);
}

template <int dim>
std::vector<std::pair<global_dof_index, double>> Model<dim>::prescribed(double t) const {
  std::vector<std::pair<global_dof_index, double>> values;
  values.reserve(constrained_.size());
  for (const auto& [i, b] : constrained_) {
    const Vector u = problem_.dirichlet[b].displacement(to_fem<dim>(support_[i]), t);
    values.emplace_back(i, u[dof_component_[i]]);
  }
  return values;
}

template <int dim>
std::vector<Vector> Model<dim>::group_resultants(const dealii::Vector<double>& r) const {
  std::vector<Vector> out(group_dofs_.size(), Vector{0, 0, 0});
  for (std::size_t g = 0; g < group_dofs_.size(); ++g)
    for (auto i : group_dofs_[g])
      out[g][dof_component_[i]] += r[i];
  return out;
}

template <int dim> std::vector<Reaction> Model<dim>::reactions() const {
  dealii::Vector<double> r(dof_.n_dofs());
  K_.vmult(r, u_);
  r -= f_;
  r += inertia_;
  const auto res = group_resultants(r);
  std::vector<Reaction> out;
  for (std::size_t g = 0; g < res.size(); ++g)
    out.push_back({group_names_[g], res[g]});
  return out;
}

template class Model<2>;
template class Model<3>;

} // namespace fem::detail

namespace fem {

std::unique_ptr<ElasticModel> make_model(const Problem& problem, const Discretisation& disc) {
  if (problem.dim == 2)
    return std::make_unique<detail::Model<2>>(problem, disc);
  if (problem.dim == 3)
    return std::make_unique<detail::Model<3>>(problem, disc);
  throw pm::ModelError("fem: dimension must be 2 or 3, got " + std::to_string(problem.dim));
}

void set_thread_limit(unsigned n) {
  dealii::MultithreadInfo::set_thread_limit(n);
}

} // namespace fem
