// Model<dim> assembly: the stiffness K_ij = int eps(phi_i) : C : eps(phi_j) dV (x thickness in
// 2-D) with WorkStream over cells, boundary loads, the lumped mass and the L2 norms.
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/work_stream.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>

#include <algorithm>
#include <cmath>

#include "fem_reference/detail/model.hpp"
#include "pm/errors.hpp"

namespace fem::detail {
namespace {

template <int dim> struct Scratch {
  Scratch(const dealii::Mapping<dim>& mapping, const dealii::FiniteElement<dim>& fe,
          const dealii::Quadrature<dim>& q)
      : values(mapping, fe, q, dealii::update_gradients | dealii::update_JxW_values),
        eps(fe.n_dofs_per_cell()), Ceps(fe.n_dofs_per_cell()) {}
  Scratch(const Scratch& o)
      : values(o.values.get_mapping(), o.values.get_fe(), o.values.get_quadrature(),
               o.values.get_update_flags()),
        eps(o.eps.size()), Ceps(o.Ceps.size()) {}
  dealii::FEValues<dim> values;
  std::vector<dealii::SymmetricTensor<2, dim>> eps, Ceps;
};

struct Copy {
  dealii::FullMatrix<double> k;
  std::vector<global_dof_index> dofs;
};

template <int dim> Point to_fem(const dealii::Point<dim>& p) {
  Point x{0, 0, 0};
  for (int d = 0; d < dim; ++d)
    x[d] = p[d];
  return x;
}

} // namespace

template <int dim> void Model<dim>::assemble_stiffness() {
  K_ = 0;
  const double t = dim == 2 ? problem_.thickness : 1.0;
  const dealii::QGauss<dim> quad(disc_.degree + 1);
  const dealii::FEValuesExtractors::Vector disp(0);
  const unsigned n = fe_->n_dofs_per_cell();
  auto worker = [&](const typename dealii::DoFHandler<dim>::active_cell_iterator& cell,
                    Scratch<dim>& s, Copy& c) {
    s.values.reinit(cell);
    c.k.reinit(n, n);
    c.dofs.resize(n);
    cell->get_dof_indices(c.dofs);
    const auto& C = materials_[cell->material_id()].C;
    for (unsigned q = 0; q < quad.size(); ++q) {
      const double w = s.values.JxW(q) * t;
      for (unsigned i = 0; i < n; ++i) {
        s.eps[i] = s.values[disp].symmetric_gradient(i, q);
        s.Ceps[i] = C * s.eps[i];
      }
      for (unsigned i = 0; i < n; ++i)
        for (unsigned j = i; j < n; ++j)
          c.k(i, j) += (s.eps[i] * s.Ceps[j]) * w;
    }
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = 0; j < i; ++j)
        c.k(i, j) = c.k(j, i);
  };
  auto copier = [&](const Copy& c) { K_.add(c.dofs, c.k, false); };
  dealii::WorkStream::run(dof_.begin_active(), dof_.end(), worker, copier,
                          Scratch<dim>(*mapping_, *fe_, quad), Copy());
  stiffness_ready_ = true;
}

template <int dim> void Model<dim>::assemble_loads(double time, dealii::Vector<double>& rhs) const {
  rhs.reinit(dof_.n_dofs());
  if (problem_.loads.empty())
    return;
  const double t = dim == 2 ? problem_.thickness : 1.0;
  const dealii::QGauss<dim - 1> quad(disc_.degree + 1);
  dealii::FEFaceValues<dim> fv(*mapping_, *fe_, quad,
                               dealii::update_values | dealii::update_quadrature_points |
                                   dealii::update_normal_vectors | dealii::update_JxW_values);
  std::vector<typename dealii::DoFHandler<dim>::active_cell_iterator> cells;
  cells.reserve(tria_.n_active_cells());
  for (const auto& cell : dof_.active_cell_iterators())
    cells.push_back(cell);
  std::vector<global_dof_index> dofs(fe_->n_dofs_per_cell());
  for (const Load& load : problem_.loads) {
    const auto g = static_cast<std::size_t>(
        std::find(group_names_.begin(), group_names_.end(), load.group) - group_names_.begin());
    // A node group carries a total force in equal parts on its nodes (a point load).
    if (problem_.groups[g].select == Group::Select::Nodes) {
      const Vector F = load.force(time);
      std::array<double, 3> count{0, 0, 0};
      for (auto i : group_dofs_[g])
        count[dof_component_[i]] += 1;
      for (auto i : group_dofs_[g])
        rhs[i] += F[dof_component_[i]] / count[dof_component_[i]];
      continue;
    }
    // TotalForce: traction F / A with A the group's boundary area [m^2].
    Vector total{0, 0, 0};
    double area = 0;
    if (load.kind == Load::Kind::TotalForce) {
      if (!load.force)
        throw pm::ModelError("fem: the load on '" + load.group + "' has no force");
      total = load.force(time);
      for (const auto& [c, f] : group_faces_[g]) {
        fv.reinit(cells[c], f);
        for (unsigned q = 0; q < quad.size(); ++q)
          area += fv.JxW(q) * t;
      }
    } else if (!load.traction) {
      throw pm::ModelError("fem: the load on '" + load.group + "' has no traction");
    }
    for (const auto& [c, f] : group_faces_[g]) {
      fv.reinit(cells[c], f);
      cells[c]->get_dof_indices(dofs);
      for (unsigned q = 0; q < quad.size(); ++q) {
        Vector tr;
        if (load.kind == Load::Kind::TotalForce) {
          for (int d = 0; d < 3; ++d)
            tr[d] = total[d] / area;
        } else {
          Vector nrm{0, 0, 0};
          for (int d = 0; d < dim; ++d)
            nrm[d] = fv.normal_vector(q)[d];
          tr = load.traction(to_fem<dim>(fv.quadrature_point(q)), nrm, time);
        }
        const double w = fv.JxW(q) * t;
        for (unsigned i = 0; i < dofs.size(); ++i) {
          const unsigned comp = fe_->system_to_component_index(i).first;
          rhs[dofs[i]] += fv.shape_value(i, q) * tr[comp] * w;
        }
      }
    }
  }
}

template <int dim> std::vector<double> Model<dim>::lumped_mass() const {
  // Gauss-Lobatto points coincide with the Q_p nodes, so the mass is diagonal:
  // M_ii = int rho phi_i^2 dV evaluated at the nodes (row-sum lumping for Q1).
  const double t = dim == 2 ? problem_.thickness : 1.0;
  const dealii::QGaussLobatto<dim> quad(disc_.degree + 1);
  dealii::FEValues<dim> fv(*mapping_, *fe_, quad,
                           dealii::update_values | dealii::update_JxW_values);
  std::vector<double> m(dof_.n_dofs(), 0.0);
  std::vector<global_dof_index> dofs(fe_->n_dofs_per_cell());
  for (const auto& cell : dof_.active_cell_iterators()) {
    fv.reinit(cell);
    cell->get_dof_indices(dofs);
    const double rho = materials_[cell->material_id()].density;
    if (!(rho > 0))
      throw pm::ModelError("fem: dynamics needs a positive density for every material");
    for (unsigned q = 0; q < quad.size(); ++q)
      for (unsigned i = 0; i < dofs.size(); ++i) {
        const double phi = fv.shape_value(i, q);
        m[dofs[i]] += rho * phi * phi * fv.JxW(q) * t;
      }
  }
  return m;
}

template <int dim> double Model<dim>::strain_energy() const {
  return 0.5 * K_.matrix_norm_square(u_);
}

template <int dim> double Model<dim>::l2_error(const VectorField& exact, double time) const {
  const dealii::QGauss<dim> quad(disc_.degree + 2);
  dealii::FEValues<dim> fv(*mapping_, *fe_, quad,
                           dealii::update_values | dealii::update_quadrature_points |
                               dealii::update_JxW_values);
  const dealii::FEValuesExtractors::Vector disp(0);
  std::vector<dealii::Tensor<1, dim>> uh(quad.size());
  double sum = 0;
  for (const auto& cell : dof_.active_cell_iterators()) {
    fv.reinit(cell);
    fv[disp].get_function_values(u_, uh);
    for (unsigned q = 0; q < quad.size(); ++q) {
      const Vector ue = exact(to_fem<dim>(fv.quadrature_point(q)), time);
      for (int d = 0; d < dim; ++d)
        sum += (uh[q][d] - ue[d]) * (uh[q][d] - ue[d]) * fv.JxW(q);
    }
  }
  return std::sqrt(sum);
}

template <int dim> double Model<dim>::l2_norm(const VectorField& exact, double time) const {
  const dealii::QGauss<dim> quad(disc_.degree + 2);
  dealii::FEValues<dim> fv(*mapping_, *fe_, quad,
                           dealii::update_quadrature_points | dealii::update_JxW_values);
  double sum = 0;
  for (const auto& cell : dof_.active_cell_iterators()) {
    fv.reinit(cell);
    for (unsigned q = 0; q < quad.size(); ++q) {
      const Vector ue = exact(to_fem<dim>(fv.quadrature_point(q)), time);
      for (int d = 0; d < dim; ++d)
        sum += ue[d] * ue[d] * fv.JxW(q);
    }
  }
  return std::sqrt(sum);
}

template void Model<2>::assemble_stiffness();
template void Model<3>::assemble_stiffness();
template void Model<2>::assemble_loads(double, dealii::Vector<double>&) const;
template void Model<3>::assemble_loads(double, dealii::Vector<double>&) const;
template std::vector<double> Model<2>::lumped_mass() const;
template std::vector<double> Model<3>::lumped_mass() const;
template double Model<2>::strain_energy() const;
template double Model<3>::strain_energy() const;
template double Model<2>::l2_error(const VectorField&, double) const;
template double Model<3>::l2_error(const VectorField&, double) const;
template double Model<2>::l2_norm(const VectorField&, double) const;
template double Model<3>::l2_norm(const VectorField&, double) const;

} // namespace fem::detail
