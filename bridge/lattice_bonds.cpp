#include "lattice_bonds.hpp"

#include <cmath>
#include <stdexcept>

namespace bridge {

SiteGeometry site_geometry(pm::LatticeKind kind, double r0) {
  if (!(r0 > 0))
    throw std::invalid_argument("lattice spacing r0 must be positive");
  if (pm::is_random_network(kind))
    throw std::invalid_argument(pm::to_string(kind) +
                                " has no site geometry: every site of a random network differs "
                                "(bridge/network_elasticity.hpp sums a built network's bonds)");
  SiteGeometry g;
  g.kind = kind;
  g.dim = pm::lattice_dim(kind);
  g.r0 = r0;
  g.site_measure = pm::site_measure(kind, r0);
  if (kind == pm::LatticeKind::Hex2D) {
    for (int k = 0; k < 6; ++k) {
      const double th = k * M_PI / 3.0;
      g.bonds.push_back({Eigen::Vector3d(r0 * std::cos(th), r0 * std::sin(th), 0.0), 0});
    }
    g.primitive.col(0) = Eigen::Vector3d(r0, 0, 0);
    g.primitive.col(1) = Eigen::Vector3d(0.5 * r0, std::sqrt(3.0) / 2.0 * r0, 0);
    g.primitive.col(2) = Eigen::Vector3d(0, 0, 1);
    return g;
  }
  const double a = pm::shell_distance(pm::LatticeKind::Bcc3D, r0, 1); // 2 r0 / sqrt(3)
  for (int sz : {-1, 1})
    for (int sy : {-1, 1})
      for (int sx : {-1, 1})
        g.bonds.push_back({0.5 * a * Eigen::Vector3d(sx, sy, sz), 0});
  if (pm::lattice_shells(kind) == 2)
    for (int d = 0; d < 3; ++d)
      for (int s : {1, -1}) {
        Eigen::Vector3d R = Eigen::Vector3d::Zero();
        R[d] = s * a;
        g.bonds.push_back({R, 1});
      }
  g.primitive.col(0) = 0.5 * a * Eigen::Vector3d(-1, 1, 1);
  g.primitive.col(1) = 0.5 * a * Eigen::Vector3d(1, -1, 1);
  g.primitive.col(2) = 0.5 * a * Eigen::Vector3d(1, 1, -1);
  return g;
}

} // namespace bridge
