#include "bond_tangent.hpp"

#include <cmath>
#include <vector>

namespace bridge {

BondSystem assemble_bond_system(const pm::BondSlots& slots, const pm::BondClassTable& classes,
                                int dim, std::size_t n, const Eigen::VectorXd& X,
                                const Eigen::VectorXd& u, bool with_tangent) {
  BondSystem out;
  const long ndof = long(dim) * long(n);
  out.force = Eigen::VectorXd::Zero(ndof);
  std::vector<Eigen::Triplet<double>> trip;
  if (with_tangent)
    trip.reserve(std::size_t(slots.stride) * n * std::size_t(2 * dim * dim));
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < slots.stride; ++k) {
      const std::size_t s = slots.slot(i, k);
      const std::size_t j = slots.neighbour[s];
      const int c = slots.bond_class[s];
      if (c == 0 || j <= i) // each bond once, from its lower-index end
        continue;
      const pm::BondClass& bc = classes.classes[std::size_t(c)];
      double d[3] = {0, 0, 0}, r2 = 0;
      for (int a = 0; a < dim; ++a) {
        const long ja = long(dim * j + a), ia = long(dim * i + a);
        d[a] = (X[ja] - X[ia]) + (u[ja] - u[ia]);
        r2 += d[a] * d[a];
      }
      const double r = std::sqrt(r2);
      // The bond's own law (pm/bond_slots.hpp): F_b(r) = w s F_c(r / s), stiffness
      // w k_c(r / s), energy w s^2 (U_c(r / s) - U_c(r_c)); s = w = 1 on regular lattices.
      const double sc = slots.scale(s), w = slots.weight(s);
      const double F = w * sc * bc.law.force(r / sc); // > 0 repulsive [N]
      out.energy += w * sc * sc * (bc.law.potential(r / sc) - bc.law.potential(bc.rest_length));
      ++out.bonds;
      double nv[3];
      for (int a = 0; a < dim; ++a) {
        nv[a] = d[a] / r;
        out.force[long(dim * j + a)] += F * nv[a];
        out.force[long(dim * i + a)] -= F * nv[a];
      }
      if (!with_tangent)
        continue;
      const double kt = w * bc.law.stiffness(r / sc); // dT/dr, T = -F
      const double geo = -F / r;                      // T / r
      for (int a = 0; a < dim; ++a)
        for (int b = 0; b < dim; ++b) {
          const double v = kt * nv[a] * nv[b] + geo * ((a == b ? 1.0 : 0.0) - nv[a] * nv[b]);
          const long ia = long(dim * i + a), ib = long(dim * i + b);
          const long ja = long(dim * j + a), jb = long(dim * j + b);
          trip.emplace_back(ia, ib, v);
          trip.emplace_back(ja, jb, v);
          trip.emplace_back(ia, jb, -v);
          trip.emplace_back(ja, ib, -v);
        }
    }
  if (with_tangent) {
    out.K.resize(ndof, ndof);
    out.K.setFromTriplets(trip.begin(), trip.end());
  }
  return out;
}

} // namespace bridge
