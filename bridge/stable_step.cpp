#include "stable_step.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "lattice_bonds.hpp"

namespace bridge {

StableStepEstimate stable_step(const LatticeMaterial& m, double max_compression, double safety) {
  if (!(max_compression >= 0 && max_compression < 1))
    throw std::invalid_argument("max_compression must lie in [0, 1)");
  if (!(safety > 0))
    throw std::invalid_argument("safety factor must be positive");
  const std::vector<ShellLaw> shells = resolve_shells(m);
  const SiteGeometry g = site_geometry(m.lattice, m.r0);
  StableStepEstimate s;
  s.mass = particle_mass(m);
  s.max_compression = max_compression;
  s.safety = safety;
  std::vector<double> k;
  double ksum = 0;
  for (const SiteBond& b : g.bonds) {
    const ShellLaw& sh = shells[b.shell];
    k.push_back(sh.law.stiffness((1.0 - max_compression) * sh.rest_length));
    ksum += k.back();
  }
  s.omega_gershgorin = std::sqrt(2.0 * ksum / s.mass);
  s.bound = 2.0 / s.omega_gershgorin;
  s.dt = safety * s.bound;

  // Reciprocal basis B = 2 pi A^-T; q = B c with c on an even grid (contains c = 1/2).
  const int dim = g.dim;
  const Eigen::Matrix3d B = 2.0 * M_PI * g.primitive.inverse().transpose();
  const int N = dim == 2 ? 96 : 32;
  double w2 = 0;
  const int nk = dim == 2 ? 1 : N;
  for (int c2 = 0; c2 < nk; ++c2)
    for (int c1 = 0; c1 < N; ++c1)
      for (int c0 = 0; c0 < N; ++c0) {
        const Eigen::Vector3d c(double(c0) / N, double(c1) / N, dim == 2 ? 0.0 : double(c2) / N);
        const Eigen::Vector3d q = B * c;
        Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
        for (std::size_t b = 0; b < g.bonds.size(); ++b) {
          const Eigen::Vector3d& R = g.bonds[b].R;
          const Eigen::Vector3d n = R.normalized();
          D += k[b] * (1.0 - std::cos(q.dot(R))) * n * n.transpose();
        }
        const double top = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(D, Eigen::EigenvaluesOnly)
                               .eigenvalues()
                               .maxCoeff();
        w2 = std::max(w2, top / s.mass);
      }
  s.omega_exact = std::sqrt(w2);
  s.exact_bound = 2.0 / s.omega_exact;
  return s;
}

} // namespace bridge
