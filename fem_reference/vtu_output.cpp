// Model<dim>::write_vtu: displacement (point data), cell-centre stress components and the
// material id (cell data) through DataOut, one .vtu per call.
#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/data_out.h>

#include <fstream>

#include "fem_reference/detail/model.hpp"
#include "pm/errors.hpp"

namespace fem::detail {

template <int dim> void Model<dim>::write_vtu(const std::string& path, double t) const {
  dealii::DataOut<dim> out;
  out.attach_dof_handler(dof_);
  std::vector<std::string> names(dim, "displacement");
  std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation> kinds(
      dim, dealii::DataComponentInterpretation::component_is_part_of_vector);
  out.add_data_vector(u_, names, dealii::DataOut<dim>::type_dof_data, kinds);

  // Stress at each cell's centre [Pa].
  const char* labels[6] = {"stress_xx", "stress_yy", "stress_zz",
                           "stress_yz", "stress_xz", "stress_xy"};
  std::vector<dealii::Vector<double>> stress(6, dealii::Vector<double>(tria_.n_active_cells()));
  dealii::Vector<double> material(tria_.n_active_cells());
  dealii::Point<dim> centre;
  for (int d = 0; d < dim; ++d)
    centre[d] = 0.5;
  dealii::FEValues<dim> fv(*mapping_, *fe_, dealii::Quadrature<dim>(centre),
                           dealii::update_gradients);
  const dealii::FEValuesExtractors::Vector disp(0);
  std::vector<dealii::SymmetricTensor<2, dim>> eps(1);
  unsigned c = 0;
  for (const auto& cell : dof_.active_cell_iterators()) {
    fv.reinit(cell);
    fv[disp].get_function_symmetric_gradients(u_, eps);
    const Voigt s = stress_from_strain(eps[0], cell->material_id());
    for (int k = 0; k < 6; ++k)
      stress[k][c] = s[k];
    material[c] = cell->material_id();
    ++c;
  }
  const int components[6] = {0, 1, 2, 3, 4, 5};
  for (int k : components) {
    if (dim == 2 && (k == 3 || k == 4))
      continue; // identically zero in 2-D
    out.add_data_vector(stress[k], labels[k], dealii::DataOut<dim>::type_cell_data);
  }
  out.add_data_vector(material, "material_id", dealii::DataOut<dim>::type_cell_data);
  out.build_patches(*mapping_, disc_.degree, dealii::DataOut<dim>::curved_inner_cells);
  dealii::DataOutBase::VtkFlags flags(t, 0);
  out.set_flags(flags);
  std::ofstream file(path);
  if (!file)
    throw pm::OutputError("fem: cannot write " + path);
  out.write_vtu(file);
  if (!file)
    throw pm::OutputError("fem: writing " + path + " failed");
}

template void Model<2>::write_vtu(const std::string&, double) const;
template void Model<3>::write_vtu(const std::string&, double) const;

} // namespace fem::detail
