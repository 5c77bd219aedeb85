#include "fracture_energy.hpp"

#include <cmath>

#include "lattice_bonds.hpp"

namespace bridge {

FractureEnergy fracture_energy(const LatticeMaterial& m, const Eigen::Vector3d& normal,
                               const std::string& label) {
  const std::vector<ShellLaw> shells = resolve_shells(m);
  const SiteGeometry g = site_geometry(m.lattice, m.r0);
  const Eigen::Vector3d n = normal.normalized();
  FractureEnergy f;
  f.label = label;
  f.normal = n;
  double cut = 0, energy = 0;
  for (const SiteBond& b : g.bonds) {
    const ShellLaw& s = shells[b.shell];
    const double dU = s.law.potential(s.break_length >= 1e150 ? 1e150 : s.break_length) -
                      s.law.potential(s.rest_length);
    const double w = 0.5 * std::abs(b.R.dot(n));
    cut += w;
    energy += w * dU;
  }
  f.bond_density = cut / g.site_measure;
  f.energy = energy / site_volume(m);
  return f;
}

std::vector<FractureEnergy> fracture_energies(const LatticeMaterial& m) {
  if (pm::lattice_dim(m.lattice) == 2)
    return {fracture_energy(m, {0, 1, 0}, "crack along a row (x)"),
            fracture_energy(m, {1, 0, 0}, "crack across the rows (y)")};
  return {fracture_energy(m, {1, 0, 0}, "{100} plane"),
          fracture_energy(m, {1, 1, 0}, "{110} plane")};
}

} // namespace bridge
