// Model<dim> point values: the cell around a point (GridTools::Cache for repeated queries),
// the shape values and gradients there, and displacement / stress from them.
#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>

#include <sstream>

#include "fem_reference/detail/model.hpp"
#include "pm/errors.hpp"

namespace fem::detail {

template <int dim> PointData<dim> Model<dim>::locate(const Point& x) const {
  if (!cache_)
    cache_ = std::make_unique<dealii::GridTools::Cache<dim>>(tria_, *mapping_);
  dealii::Point<dim> p;
  for (int d = 0; d < dim; ++d)
    p[d] = x[d];
  const auto [cell, unit] = dealii::GridTools::find_active_cell_around_point(
      *cache_, p, typename dealii::Triangulation<dim>::active_cell_iterator(), {}, 1e-8);
  if (cell == tria_.end()) {
    std::ostringstream msg;
    msg << "fem: point (" << x[0] << ", " << x[1];
    if (dim == 3)
      msg << ", " << x[2];
    msg << ") lies outside the mesh";
    throw pm::ModelError(msg.str());
  }
  const typename dealii::DoFHandler<dim>::active_cell_iterator dcell(&tria_, cell->level(),
                                                                     cell->index(), &dof_);
  dealii::FEValues<dim> fv(*mapping_, *fe_, dealii::Quadrature<dim>(unit),
                           dealii::update_values | dealii::update_gradients);
  fv.reinit(dcell);
  PointData<dim> pd;
  const unsigned n = fe_->n_dofs_per_cell();
  pd.dofs.resize(n);
  dcell->get_dof_indices(pd.dofs);
  pd.material = dcell->material_id();
  for (unsigned i = 0; i < n; ++i) {
    const unsigned c = fe_->system_to_component_index(i).first;
    pd.component.push_back(c);
    pd.value.push_back(fv.shape_value_component(i, 0, c));
    pd.gradient.push_back(fv.shape_grad_component(i, 0, c));
  }
  return pd;
}

template <int dim>
Vector Model<dim>::value_at(const PointData<dim>& pd, const dealii::Vector<double>& u) const {
  Vector v{0, 0, 0};
  for (unsigned i = 0; i < pd.dofs.size(); ++i)
    v[pd.component[i]] += pd.value[i] * u[pd.dofs[i]];
  return v;
}

template <int dim>
Voigt Model<dim>::stress_from_strain(const dealii::SymmetricTensor<2, dim>& eps,
                                     unsigned material) const {
  const auto& m = materials_[material];
  const dealii::SymmetricTensor<2, dim> s = m.C * eps;
  Voigt out{};
  out[0] = s[0][0];
  out[1] = s[1][1];
  out[5] = s[0][1];
  if constexpr (dim == 3) {
    out[2] = s[2][2];
    out[3] = s[1][2];
    out[4] = s[0][2];
  } else {
    out[2] = m.zz_row[0] * eps[0][0] + m.zz_row[1] * eps[1][1] + m.zz_row[2] * 2 * eps[0][1];
  }
  return out;
}

template <int dim>
Voigt Model<dim>::stress_at(const PointData<dim>& pd, const dealii::Vector<double>& u) const {
  dealii::SymmetricTensor<2, dim> eps;
  for (unsigned i = 0; i < pd.dofs.size(); ++i) {
    const unsigned c = pd.component[i];
    for (unsigned d = 0; d < dim; ++d) {
      // eps_cd = (du_c/dx_d + du_d/dx_c) / 2; the symmetric tensor sums both halves.
      const double g = pd.gradient[i][d] * u[pd.dofs[i]];
      if (c == d)
        eps[c][c] += g;
      else
        eps[c][d] += 0.5 * g;
    }
  }
  return stress_from_strain(eps, pd.material);
}

template <int dim> Vector Model<dim>::displacement(const Point& x) const {
  return value_at(locate(x), u_);
}

template <int dim> Voigt Model<dim>::stress(const Point& x) const {
  return stress_at(locate(x), u_);
}

template PointData<2> Model<2>::locate(const Point&) const;
template PointData<3> Model<3>::locate(const Point&) const;
template Vector Model<2>::value_at(const PointData<2>&, const dealii::Vector<double>&) const;
template Vector Model<3>::value_at(const PointData<3>&, const dealii::Vector<double>&) const;
template Voigt Model<2>::stress_at(const PointData<2>&, const dealii::Vector<double>&) const;
template Voigt Model<3>::stress_at(const PointData<3>&, const dealii::Vector<double>&) const;
template Voigt Model<2>::stress_from_strain(const dealii::SymmetricTensor<2, 2>&, unsigned) const;
template Voigt Model<3>::stress_from_strain(const dealii::SymmetricTensor<2, 3>&, unsigned) const;
template Vector Model<2>::displacement(const Point&) const;
template Vector Model<3>::displacement(const Point&) const;
template Voigt Model<2>::stress(const Point&) const;
template Voigt Model<3>::stress(const Point&) const;

} // namespace fem::detail
