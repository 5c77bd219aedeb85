#include "finite_specimen.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include "bond_tangent.hpp"
#include "forward_report.hpp"
#include "pm/bond_forces.hpp"
#include "pm/shapes.hpp"

namespace bridge {

FiniteSpecimenModulus finite_specimen_modulus(const LatticeMaterial& m, int nx, int ny, int axis,
                                              double strain) {
  if (axis != 0 && axis != 1)
    throw std::invalid_argument("finite specimen: axis must be 0 (x) or 1 (y)");
  if (m.lattice != pm::LatticeKind::Hex2D)
    throw std::invalid_argument("finite-specimen modulus is implemented for hex2d");
  if (nx < 3 || ny < 2)
    throw std::invalid_argument("finite specimen needs nx >= 3 and ny >= 2");
  validate(m);
  const double r0 = m.r0, h = std::sqrt(3.0) / 2.0 * r0;
  const pm::ModelSpec spec = single_phase_model_spec(
      m, pm::make_box(2, {0, 0, 0}, {(nx - 1) * r0 + 0.5 * r0, (ny - 1) * h, 0}));
  pm::BuiltModel built = pm::build_model(spec);
  built.model.classes.finalize();
  const pm::Particles& p = built.state.particles;
  const pm::BondSlots& slots = built.state.slots;
  const std::size_t n = p.size();

  // Rows by height; grips: first and last particle of each row (axis x) or the bottom and
  // top rows (axis y).
  std::map<long, std::vector<std::size_t>> rows;
  for (std::size_t i = 0; i < n; ++i)
    rows[std::lround(p.x[1][i] / h)].push_back(i);
  if (int(rows.size()) != ny)
    throw std::logic_error("finite specimen: unexpected row count");
  std::vector<std::size_t> near_grip, far_grip;
  if (axis == 0) {
    for (const auto& [j, row] : rows) {
      auto by_x = [&](std::size_t a, std::size_t b) { return p.x[0][a] < p.x[0][b]; };
      near_grip.push_back(*std::min_element(row.begin(), row.end(), by_x));
      far_grip.push_back(*std::max_element(row.begin(), row.end(), by_x));
    }
  } else {
    near_grip = rows.begin()->second;
    far_grip = rows.rbegin()->second;
  }
  // Linearised stiffness K (2n x 2n): the shared bond assembly at the rest positions, where
  // every bond is at its rest length (T = 0) and K_b = k n n^T.
  Eigen::VectorXd x0(long(2 * n));
  for (std::size_t i = 0; i < n; ++i) {
    x0[long(2 * i)] = p.x[0][i];
    x0[long(2 * i + 1)] = p.x[1][i];
  }
  const Eigen::SparseMatrix<double> K =
      assemble_bond_system(slots, built.model.classes, 2, n, x0, Eigen::VectorXd::Zero(x0.size()))
          .K;
  const long ndof = long(2 * n);

  // Prescribed dofs and values.
  const int lateral = 1 - axis;
  std::vector<char> fixed(ndof, 0);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(ndof);
  for (const auto* grip : {&near_grip, &far_grip})
    for (std::size_t i : *grip) {
      fixed[2 * i + axis] = 1;
      u[2 * i + axis] = strain * p.x[axis][i];
    }
  fixed[2 * near_grip[near_grip.size() / 2] + lateral] = 1; // no rigid translation
  std::vector<long> map(ndof, -1);
  long nf = 0;
  for (long d = 0; d < ndof; ++d)
    if (!fixed[d])
      map[d] = nf++;
  std::vector<Eigen::Triplet<double>> tf;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nf);
  for (int col = 0; col < K.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it) {
      const long r = it.row(), c = it.col();
      if (map[r] < 0)
        continue;
      if (map[c] >= 0)
        tf.emplace_back(map[r], map[c], it.value());
      else
        rhs[map[r]] -= it.value() * u[c];
    }
  Eigen::SparseMatrix<double> Kff(nf, nf);
  Kff.setFromTriplets(tf.begin(), tf.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(Kff);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("finite specimen: factorisation failed");
  const Eigen::VectorXd uf = solver.solve(rhs);
  for (long d = 0; d < ndof; ++d)
    if (map[d] >= 0)
      u[d] = uf[map[d]];

  const Eigen::VectorXd f = K * u;
  double F = 0, x_near = 0, x_far = 0;
  for (std::size_t i : far_grip) {
    F += f[2 * i + axis];
    x_far += p.x[axis][i];
  }
  for (std::size_t i : near_grip)
    x_near += p.x[axis][i];
  const double L = x_far / double(far_grip.size()) - x_near / double(near_grip.size());
  const double B = axis == 0 ? ny * h : nx * r0;
  FiniteSpecimenModulus out;
  out.nx = nx;
  out.ny = ny;
  out.axis = axis;
  out.particles = n;
  out.strain = strain;
  out.E_eff = F / (B * m.thickness * strain);
  out.U_linear = 0.5 * u.dot(f);
  pm::Particles moved = p;
  for (std::size_t i = 0; i < n; ++i) {
    moved.x[0][i] += u[2 * i];
    moved.x[1][i] += u[2 * i + 1];
  }
  out.U_pm = pm::bond_energy(slots, built.model.classes, moved);
  out.E_energy = 2 * out.U_pm / (strain * strain * L * B * m.thickness);
  out.E_cauchy_born = young_modulus(m);
  return out;
}

} // namespace bridge
