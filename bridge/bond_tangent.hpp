// Internal bond forces and the tangent stiffness of a pm bond network at given positions:
// the one assembly the linearised finite-specimen modulus (finite_specimen.cpp) and the
// Newton static solver of validation/static_equilibrium share.
//
// Bond b between i and j, d = x_j - x_i, r = |d|, n = d / r; pm's law F(r) (> 0 repulsive,
// pm/force_law.hpp) of the bond's class. The bond pushes j by F n and i by -F n. With the
// bond tension T = -F and k_t = dT/dr = -dF/dr (PowerLaw::stiffness), the tangent of the
// restoring force is
//     K_b = k_t n n^T + (T / r) (I - n n^T)                                    [N/m]
// (axial stiffness plus the geometric term of a pre-stressed bond), assembled as
//     K_ii += K_b, K_jj += K_b, K_ij = K_ji -= K_b,
// so that f_int(x + du) = f_int(x) - K du + O(du^2). At the rest lengths T = 0 and K is
// the linear network k n n^T.
#pragma once

#include <Eigen/Sparse>

#include "pm/bond_classes.hpp"
#include "pm/bond_slots.hpp"

namespace bridge {

struct BondSystem {
  Eigen::VectorXd force;         // internal bond force on every dof (dim * i + c) [N]
  Eigen::SparseMatrix<double> K; // tangent stiffness, dim n x dim n [N/m]
  double energy = 0;             // sum of U(r) - U(r_rest) over intact bonds [J]
  std::size_t bonds = 0;
};

// X: reference positions, u: displacements, dof dim * i + c [m]; n particles. Bond vectors
// are formed as (X_j - X_i) + (u_j - u_i), so the displacement's small differences are not
// lost against the positions' size (the residual's round-off floor is then ~ eps k r_rest,
// not ~ eps k |X|). The classes need not be finalize()d.
BondSystem assemble_bond_system(const pm::BondSlots& slots, const pm::BondClassTable& classes,
                                int dim, std::size_t n, const Eigen::VectorXd& X,
                                const Eigen::VectorXd& u, bool with_tangent = true);

} // namespace bridge
