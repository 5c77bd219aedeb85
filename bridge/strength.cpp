#include "strength.hpp"

#include <cmath>
#include <stdexcept>

#include <boost/math/tools/roots.hpp>

#include "cauchy_born.hpp"
#include "elastic_constants.hpp"
#include "voigt.hpp"

namespace bridge {
namespace {

// Orthonormal frame with first axis n (rows of Q); 2-D keeps the third axis on z.
Eigen::Matrix3d frame_along(const Eigen::Vector3d& n, int dim) {
  Eigen::Matrix3d Q;
  Q.row(0) = n.transpose();
  if (dim == 2) {
    Q.row(1) = Eigen::Vector3d(-n[1], n[0], 0).transpose();
    Q.row(2) = Eigen::Vector3d(0, 0, 1).transpose();
    return Q;
  }
  const Eigen::Vector3d helper =
      std::abs(n[0]) < 0.9 ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 1, 0);
  const Eigen::Vector3d t1 = (helper - helper.dot(n) * n).normalized();
  Q.row(1) = t1.transpose();
  Q.row(2) = n.cross(t1).transpose();
  return Q;
}

// Uniaxial stress state at axial Green strain e (first Voigt component), the others solved
// by Newton from `free` (updated in place): S_I = 0 for I >= 1.
struct Uniaxial {
  const BondSum& sum;
  int n; // Voigt size

  Eigen::Matrix3d strain(double e, const Eigen::VectorXd& free) const {
    Eigen::VectorXd g(n);
    g[0] = e;
    g.tail(n - 1) = free;
    return strain_from_voigt(sum.dim, g);
  }
  CauchyBornState solve(double e, Eigen::VectorXd& free) const {
    double previous = 1e300;
    for (int it = 0; it < 60; ++it) {
      const CauchyBornState st = cauchy_born(sum, strain(e, free));
      const Eigen::VectorXd res = st.stress.tail(n - 1);
      const Eigen::MatrixXd J = st.tangent.bottomRightCorner(n - 1, n - 1);
      const Eigen::VectorXd step = J.ldlt().solve(-res);
      if (!step.allFinite())
        break;
      free += step;
      // Quadratic convergence until the round-off floor (bond lengths carry a relative error
      // ~1e-16, so strains ~1e-16 absolute): stop once the step stops shrinking there.
      const double size = step.lpNorm<Eigen::Infinity>();
      if (size < 1e-18 || (size < 1e-13 && size >= 0.5 * previous))
        return cauchy_born(sum, strain(e, free));
      previous = size;
    }
    throw std::runtime_error("uniaxial strength: the transverse Newton solve did not converge");
  }
  // max_b r_b / r_c,b - 1 and the limiting bond.
  double margin(const Eigen::Matrix3d& E, std::size_t* limiting = nullptr) const {
    Eigen::Matrix3d metric = Eigen::Matrix3d::Identity() + 2.0 * E;
    double worst = -1e300;
    for (std::size_t b = 0; b < sum.R.size(); ++b) {
      const double r = std::sqrt(sum.R[b].dot(metric * sum.R[b]));
      const double g = r / sum.critical[b] - 1.0;
      if (g > worst) {
        worst = g;
        if (limiting)
          *limiting = b;
      }
    }
    return worst;
  }
};

void require_stable(const LatticeMaterial& m, const Eigen::MatrixXd& C) {
  if (C.rows() == 6) {
    const CubicConstants c = cubic_constants(C);
    if (!c.stable)
      throw std::invalid_argument("no tensile strength for an unstable lattice (" +
                                  pm::to_string(m.lattice) + "): " + c.stability);
  }
  if (Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C).eigenvalues().minCoeff() <=
      1e-12 * C.norm())
    throw std::invalid_argument(
        "no tensile strength: the lattice stiffness is not positive definite");
}

} // namespace

DirectionalStrength uniaxial_strength(const LatticeMaterial& m, const Eigen::Vector3d& n_in,
                                      const std::string& label) {
  const BondSum base = make_bond_sum(m);
  const Eigen::MatrixXd C0 = cauchy_born(base, Eigen::Matrix3d::Zero()).tangent;
  require_stable(m, C0);
  const Eigen::Vector3d n = n_in.normalized();
  const Eigen::Matrix3d Q = frame_along(n, base.dim);
  const BondSum sum = rotated(base, Q);
  const int nv = voigt_size(base.dim);
  const Uniaxial u{sum, nv};

  double min_crit = 1e300;
  for (std::size_t b = 0; b < sum.R.size(); ++b)
    min_crit = std::min(min_crit, sum.critical[b] / sum.rest[b] - 1.0);
  const double h = min_crit / 16.0;

  // March the axial strain until some bond passes its critical length, then bracket.
  Eigen::VectorXd free = Eigen::VectorXd::Zero(nv - 1);
  Eigen::VectorXd free_lo = free;
  double lo = 0.0, hi = 0.0;
  for (int k = 1;; ++k) {
    hi = k * h;
    if (hi > 2.0)
      throw std::runtime_error("uniaxial strength: no bond reaches its critical length");
    Eigen::VectorXd trial = free_lo;
    u.solve(hi, trial);
    if (u.margin(u.strain(hi, trial)) >= 0.0)
      break;
    lo = hi;
    free_lo = trial;
  }
  auto g = [&](double e) {
    Eigen::VectorXd trial = free_lo;
    u.solve(e, trial);
    return u.margin(u.strain(e, trial));
  };
  boost::math::tools::eps_tolerance<double> tol(52);
  std::uintmax_t iters = 200;
  const auto [a, b] = boost::math::tools::toms748_solve(g, lo, hi, g(lo), g(hi), tol, iters);
  const double e_event = std::abs(g(a)) <= std::abs(g(b)) ? a : b; // the closer end
  Eigen::VectorXd trial = free_lo;
  const CauchyBornState st = u.solve(e_event, trial);
  const Eigen::Matrix3d E = u.strain(e_event, trial);
  std::size_t lim = 0;
  u.margin(E, &lim);

  DirectionalStrength d;
  d.label = label;
  d.direction = n;
  const double lambda = std::sqrt(1.0 + 2.0 * E(0, 0));
  const double J = std::sqrt((Eigen::Matrix3d::Identity() + 2.0 * E).determinant());
  d.stress = st.stress[0] * lambda;
  d.true_stress = st.stress[0] * lambda * lambda / J;
  d.strain = lambda - 1.0;
  d.lateral_strain = std::sqrt(1.0 + 2.0 * E(1, 1)) - 1.0;
  d.limiting_shell = sum.shell[lim];
  d.limited_by_peak = sum.critical_is_peak[lim];
  const Eigen::Matrix3d metric = Eigen::Matrix3d::Identity() + 2.0 * E;
  d.bond_stretch = std::sqrt(sum.R[lim].dot(metric * sum.R[lim])) / sum.rest[lim] - 1.0;
  return d;
}

StrengthEstimate tensile_strength(const LatticeMaterial& m) {
  StrengthEstimate s;
  if (pm::lattice_dim(m.lattice) == 2) {
    s.directions.push_back(uniaxial_strength(m, {1, 0, 0}, "x (along a bond row)"));
    s.directions.push_back(uniaxial_strength(m, {0, 1, 0}, "y (across the rows)"));
  } else {
    s.directions.push_back(uniaxial_strength(m, {1, 0, 0}, "[100]"));
    s.directions.push_back(uniaxial_strength(m, {1, 1, 0}, "[110]"));
    s.directions.push_back(uniaxial_strength(m, {1, 1, 1}, "[111]"));
  }
  s.weakest = 0;
  for (std::size_t k = 1; k < s.directions.size(); ++k)
    if (s.directions[k].stress < s.directions[s.weakest].stress)
      s.weakest = k;
  s.tensile_strength = s.directions[s.weakest].stress;
  return s;
}

} // namespace bridge
