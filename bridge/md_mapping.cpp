#include "md_mapping.hpp"

#include <cmath>
#include <stdexcept>

namespace bridge {

MdMapping map_lj_to_pm(const LjModel& md, pm::LatticeKind lattice, double r0, double next_ratio) {
  if (!(md.epsilon > 0 && md.sigma > 0 && md.mass > 0))
    throw std::invalid_argument("LJ model needs positive epsilon, sigma and mass");
  if (!(r0 > 0))
    throw std::invalid_argument("lattice spacing r0 must be positive");
  if (lattice == pm::LatticeKind::Bcc3DNearest)
    throw std::invalid_argument("cannot map to bcc3d_nearest: the lattice is unstable (C11 = C12)");
  if (lattice == pm::LatticeKind::Bcc3D && !(next_ratio > 0))
    throw std::invalid_argument("bcc3d needs a positive next-shell ratio k2/k1");
  MdMapping out;
  const double s6 = std::pow(md.sigma, 6);
  out.md_law = pm::PowerLaw{7, 13, 24 * md.epsilon * s6, 48 * md.epsilon * s6 * s6};
  out.md_spacing = out.md_law.rest_length();
  out.scale = r0 / out.md_spacing;
  out.time_scale = out.scale;
  out.energy_scale = out.scale * out.scale * out.scale;
  const double k_md = out.md_law.stiffness(out.md_spacing);

  auto make = [&](double spacing, double k, double density) {
    if (lattice == pm::LatticeKind::Hex2D)
      return make_hex_material(7, 13, k, spacing, spacing, density);
    return make_bcc_material(7, 13, k, 7, 13, next_ratio * k, spacing, density);
  };
  LatticeMaterial probe = make(out.md_spacing, k_md, 1.0);
  const double rho = md.mass / site_volume(probe);
  out.md = make(out.md_spacing, k_md, rho);
  // The MD lattice's nearest law must be exactly the LJ law (G from k at r_eq).
  out.md.bond.nearest.k.reset();
  out.md.bond.nearest.G = out.md_law.G;
  out.pm = make(r0, out.scale * k_md, rho);
  out.pm.bond.name = "lj-scaled";
  return out;
}

} // namespace bridge
