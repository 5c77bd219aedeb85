#include "elastic_constants.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "voigt.hpp"

namespace bridge {

PlateConstants plate_constants(const Eigen::MatrixXd& C) {
  if (C.rows() != 3 || C.cols() != 3)
    throw std::invalid_argument("plate constants need a 3x3 C");
  PlateConstants c;
  c.lambda = C(0, 1);
  c.mu = C(2, 2);
  const double l = c.lambda, m = c.mu;
  c.E = 4 * m * (l + m) / (l + 2 * m);
  c.nu = l / (l + 2 * m);
  c.bulk = l + m;
  c.E_plane_strain = m * (3 * l + 2 * m) / (l + m);
  c.nu_plane_strain = l / (2 * (l + m));
  c.bulk_plane_strain = l + 2 * m / 3;
  c.anisotropy = (std::abs(C(0, 0) - C(1, 1)) + std::abs(2 * C(2, 2) - (C(0, 0) - C(0, 1)))) /
                 std::abs(C(0, 0));
  return c;
}

CubicConstants cubic_constants(const Eigen::MatrixXd& C) {
  if (C.rows() != 6 || C.cols() != 6)
    throw std::invalid_argument("cubic constants need a 6x6 C");
  CubicConstants c;
  c.C11 = C(0, 0);
  c.C12 = C(0, 1);
  c.C44 = C(3, 3);
  const double d = c.C11 - c.C12;
  const double scale = std::abs(c.C11) + std::abs(c.C12) + std::abs(c.C44);
  const double tol = 1e-12 * scale; // C' below round-off of the lattice sum counts as zero
  c.shear_prime = 0.5 * d;
  c.zener = d > tol ? 2 * c.C44 / d : std::numeric_limits<double>::infinity();
  c.bulk = (c.C11 + 2 * c.C12) / 3;
  c.E100 = d * (c.C11 + 2 * c.C12) / (c.C11 + c.C12);
  c.nu100 = c.C12 / (c.C11 + c.C12);
  c.shear_voigt = (d + 3 * c.C44) / 5;
  c.shear_reuss = 5 * d * c.C44 / (4 * c.C44 + 3 * d);
  std::ostringstream why;
  if (!(d > tol))
    why << "unstable: C11 - C12 = " << d << " Pa is not positive (C' = (C11 - C12)/2 = 0: no "
        << "stiffness against the tetragonal shear; a nearest-neighbour-only BCC lattice of "
           "central "
        << "forces has C11 = C12 = C44)";
  else if (!(c.C11 + 2 * c.C12 > tol))
    why << "unstable: C11 + 2 C12 = " << c.C11 + 2 * c.C12 << " Pa is not positive";
  else if (!(c.C44 > tol))
    why << "unstable: C44 = " << c.C44 << " Pa is not positive";
  c.stable = why.str().empty();
  c.stability = c.stable ? "stable" : why.str();
  if (c.stable) {
    c.E110 = directional_young(C, Eigen::Vector3d(1, 1, 0).normalized());
    c.E111 = directional_young(C, Eigen::Vector3d(1, 1, 1).normalized());
    const double G = 0.5 * (c.shear_voigt + c.shear_reuss), K = c.bulk;
    c.E_hill = 9 * K * G / (3 * K + G);
    c.nu_hill = (3 * K - 2 * G) / (2 * (3 * K + G));
  }
  return c;
}

double directional_young(const Eigen::MatrixXd& C, const Eigen::Vector3d& n) {
  const int dim = C.rows() == 3 ? 2 : 3;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(C);
  if (!lu.isInvertible())
    return 0.0;
  const Eigen::MatrixXd S = lu.inverse();
  // Unit uniaxial stress n n in Voigt form (tensor components); the strain's nn component.
  Eigen::VectorXd s(C.rows());
  for (int I = 0; I < C.rows(); ++I) {
    const auto [i, j] = voigt_pair(dim, I);
    s[I] = n[i] * n[j];
  }
  // gamma = S s (engineering shears); e_nn = n.e.n = sum_I gamma_I n_i n_j (each shear once).
  const Eigen::VectorXd g = S * s;
  double enn = 0;
  for (int I = 0; I < C.rows(); ++I) {
    const auto [i, j] = voigt_pair(dim, I);
    enn += g[I] * n[i] * n[j];
  }
  return 1.0 / enn;
}

} // namespace bridge
