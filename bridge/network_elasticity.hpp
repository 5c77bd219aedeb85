// The affine (Cauchy-Born) elastic constants of a built bond network from its own bonds: the
// bridge's forward estimate for random networks (pm/random_network.hpp), and the same sum for
// any built model.
//
// Every intact bond b (rest length L_b = s_b r_c, stiffness at rest w_b k_c, unit vector n_b)
// strained affinely by a small strain eps stores (1/2) w_b k_c (n.eps.n)^2 L_b^2, so
//   C_ijkl = (1/V) sum_b w_b k_c L_b^2 n_i n_j n_k n_l                                 [Pa]
// with V the specimen's volume (2-D: area times plate thickness). A scaled bond's law
// F_b(r) = w s F_c(r / s) is itself a power law (G' = w s^(p+1) G, H' = w s^(q+1) H), so the
// sum is bridge::cauchy_born's over the whole specimen, each bond listed from both ends.
//
// This is an upper bound of the network's stiffness: the affine displacement field is
// kinematically admissible, so its energy bounds the relaxed (true) energy from above
// (minimum potential energy); in a disordered network the particles relax non-affinely and
// the measured E_eff is lower. With the Voronoi stiffness rule (w_b proportional to facet /
// length) and isotropic bond directions the sum is lambda = mu, i.e. nu = 1/3 in 2-D plane
// stress and nu = 1/4 in 3-D, and E = 2 k / (sqrt(3) t) (2-D) or 2 k / (sqrt(3) r0) (3-D):
// the hex lattice's value, and its 3-D analogue.
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "cauchy_born.hpp"
#include "pm/model.hpp"

namespace bridge {

// Every intact bond of the state, from both ends, with its scaled law, over volume V [m^3].
// With `include` (one flag per particle) only the slots of included particles are listed:
// a bond with one end inside counts half, so V is then the included particles' volume.
BondSum network_bond_sum(const pm::Model& model, const pm::State& state, double volume,
                         const std::vector<char>* include = nullptr);

// Six loading directions: 2-D every 30 degrees from +x; 3-D the six axes of a regular
// icosahedron (the most even spread of six directions).
std::vector<Eigen::Vector3d> loading_directions(int dim);

struct NetworkElasticity {
  Eigen::MatrixXd C;                      // affine stiffness, Voigt [Pa] (2-D: 3-D reading)
  double volume = 0;                      // [m^3]
  std::vector<Eigen::Vector3d> direction; // loading_directions(dim)
  std::vector<double> E;                  // Young's modulus along each (2-D: plane stress) [Pa]
  double E_mean = 0;                      // [Pa]
  double E_spread = 0;                    // max |E - E_mean| / E_mean [-]
  double nu = 0;                          // isotropic reading: 2-D plane stress C12 / C11,
                                          // 3-D lambda / (2 (lambda + mu)) from the mean C11, C12
};

// The affine constants of a built model over the given volume [m^3] (of the included
// particles, as network_bond_sum).
NetworkElasticity affine_network_elasticity(const pm::Model& model, const pm::State& state,
                                            double volume,
                                            const std::vector<char>* include = nullptr);

} // namespace bridge
