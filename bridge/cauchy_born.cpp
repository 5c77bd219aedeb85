#include "cauchy_born.hpp"

#include <cmath>
#include <stdexcept>

#include "voigt.hpp"

namespace bridge {

BondSum make_bond_sum(const LatticeMaterial& m) {
  const std::vector<ShellLaw> shells = resolve_shells(m);
  const SiteGeometry g = site_geometry(m.lattice, m.r0);
  BondSum s;
  s.dim = g.dim;
  s.volume = site_volume(m);
  for (const SiteBond& b : g.bonds) {
    s.R.push_back(b.R);
    s.law.push_back(shells[b.shell].law);
    s.rest.push_back(shells[b.shell].rest_length);
    s.critical.push_back(shells[b.shell].critical_length);
    s.shell.push_back(b.shell);
    s.critical_is_peak.push_back(shells[b.shell].break_length >=
                                 shells[b.shell].law.peak_distance());
  }
  return s;
}

BondSum rotated(const BondSum& s, const Eigen::Matrix3d& Q) {
  BondSum out = s;
  for (Eigen::Vector3d& R : out.R)
    R = Q * R;
  return out;
}

CauchyBornState cauchy_born(const BondSum& s, const Eigen::Matrix3d& E) {
  const int n = voigt_size(s.dim);
  CauchyBornState st;
  st.stress = Eigen::VectorXd::Zero(n);
  st.tangent = Eigen::MatrixXd::Zero(n, n);
  Eigen::Matrix3d metric = Eigen::Matrix3d::Identity() + 2.0 * E; // C = F^T F = I + 2E
  if (s.dim == 2) {
    metric.row(2).setZero();
    metric.col(2).setZero();
    metric(2, 2) = 1.0;
  }
  const double w = 0.5 / s.volume;
  for (std::size_t b = 0; b < s.R.size(); ++b) {
    const Eigen::Vector3d& R = s.R[b];
    const double r2 = R.dot(metric * R);
    if (!(r2 > 0))
      throw std::domain_error("Cauchy-Born: strain collapses a bond");
    const double r = std::sqrt(r2);
    const pm::PowerLaw& law = s.law[b];
    const double F = law.force(r);
    const double k = law.stiffness(r);
    st.energy_density += w * (law.potential(r) - law.potential(s.rest[b]));
    Eigen::VectorXd RR(n);
    for (int I = 0; I < n; ++I) {
      const auto [i, j] = voigt_pair(s.dim, I);
      RR[I] = R[i] * R[j];
    }
    st.stress += w * (-F / r) * RR;
    st.tangent += w * (k + F / r) / r2 * RR * RR.transpose();
  }
  return st;
}

// A random network's forward estimate is the isotropic limit of its affine sum
// (network_elasticity.hpp): lambda = mu = sqrt(3) k / (4 t) in 2-D (the hex lattice's) and
// 4 k / (5 sqrt(3) r0) in 3-D, with k the bond type's stiffness at rest.
Eigen::MatrixXd isotropic_network_stiffness(const LatticeMaterial& m) {
  validate(m);
  const std::vector<ShellLaw> shells = resolve_shells(m);
  const double k = shells[0].law.stiffness(shells[0].rest_length);
  const int dim = pm::lattice_dim(m.lattice);
  const double lame =
      dim == 2 ? std::sqrt(3.0) * k / (4.0 * m.thickness) : 4.0 * k / (5.0 * std::sqrt(3.0) * m.r0);
  const int n = voigt_size(dim);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (int I = 0; I < dim; ++I) {
    for (int J = 0; J < dim; ++J)
      C(I, J) = lame;
    C(I, I) = 3.0 * lame; // lambda + 2 mu
  }
  for (int I = dim; I < n; ++I)
    C(I, I) = lame; // mu
  return C;
}

Eigen::MatrixXd elastic_stiffness(const LatticeMaterial& m) {
  if (pm::is_random_network(m.lattice))
    return isotropic_network_stiffness(m);
  return cauchy_born(make_bond_sum(m), Eigen::Matrix3d::Zero()).tangent;
}

Eigen::MatrixXd elastic_stiffness_2d(const LatticeMaterial& m) {
  if (pm::lattice_dim(m.lattice) != 2)
    throw std::invalid_argument("2-D stiffness is defined for the 2-D lattices only");
  return elastic_stiffness(m) * m.thickness;
}

Eigen::Matrix3d strain_from_voigt(int dim, const Eigen::VectorXd& gamma) {
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
  for (int I = 0; I < voigt_size(dim); ++I) {
    const auto [i, j] = voigt_pair(dim, I);
    const double v = i == j ? gamma[I] : 0.5 * gamma[I];
    E(i, j) = v;
    E(j, i) = v;
  }
  return E;
}

} // namespace bridge
