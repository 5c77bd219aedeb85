#include "lattice_material.hpp"

#include <algorithm>
#include <stdexcept>

namespace bridge {

void validate(const LatticeMaterial& m) {
  if (!(m.r0 > 0))
    throw std::invalid_argument("lattice spacing r0 must be positive");
  if (!(m.density > 0))
    throw std::invalid_argument("density must be positive");
  if (pm::lattice_dim(m.lattice) == 2 && !(m.thickness > 0))
    throw std::invalid_argument("the hex2d lattice needs a positive plate thickness t");
  if (pm::lattice_shells(m.lattice) == 2 && !m.bond.next)
    throw std::invalid_argument("the bcc3d lattice needs a next-nearest law");
}

std::vector<ShellLaw> resolve_shells(const LatticeMaterial& m) {
  validate(m);
  std::vector<ShellLaw> out;
  for (int s = 0; s < pm::lattice_shells(m.lattice); ++s) {
    ShellLaw sl;
    sl.rest_length = pm::shell_distance(m.lattice, m.r0, s);
    sl.law = pm::resolve_shell_law(s == 0 ? m.bond.nearest : *m.bond.next, sl.rest_length);
    sl.break_length = pm::resolve_break_length(m.bond, sl.law, sl.rest_length);
    sl.critical_length = std::min(sl.break_length, sl.law.peak_distance());
    out.push_back(sl);
  }
  return out;
}

double site_volume(const LatticeMaterial& m) {
  const double s = pm::site_measure(m.lattice, m.r0);
  return pm::lattice_dim(m.lattice) == 2 ? s * m.thickness : s;
}

double particle_mass(const LatticeMaterial& m) {
  return m.density * site_volume(m);
}

pm::BondTypeSpec make_bond_type(const std::string& name, const std::string& phase_a,
                                const std::string& phase_b, int p, int q, double k,
                                pm::BreakRule rule, double critical_stretch) {
  pm::BondTypeSpec b;
  b.name = name;
  b.phase_a = phase_a;
  b.phase_b = phase_b;
  b.nearest.p = p;
  b.nearest.q = q;
  b.nearest.k = k;
  b.rule = rule;
  b.critical_stretch = critical_stretch;
  return b;
}

LatticeMaterial make_hex_material(int p, int q, double k, double r0, double thickness,
                                  double density, pm::BreakRule rule, double critical_stretch) {
  LatticeMaterial m;
  m.lattice = pm::LatticeKind::Hex2D;
  m.r0 = r0;
  m.thickness = thickness;
  m.density = density;
  m.bond = make_bond_type("rock-rock", "rock", "rock", p, q, k, rule, critical_stretch);
  return m;
}

LatticeMaterial make_bcc_material(int p, int q, double k, int p2, int q2, double k2, double r0,
                                  double density, pm::BreakRule rule, double critical_stretch) {
  LatticeMaterial m;
  m.lattice = pm::LatticeKind::Bcc3D;
  m.r0 = r0;
  m.density = density;
  m.bond = make_bond_type("rock-rock", "rock", "rock", p, q, k, rule, critical_stretch);
  pm::ShellLawSpec next;
  next.p = p2;
  next.q = q2;
  next.k = k2;
  m.bond.next = next;
  return m;
}

LatticeMaterial make_bcc_nearest_material(int p, int q, double k, double r0, double density) {
  LatticeMaterial m;
  m.lattice = pm::LatticeKind::Bcc3DNearest;
  m.r0 = r0;
  m.density = density;
  m.bond = make_bond_type("rock-rock", "rock", "rock", p, q, k, pm::BreakRule::PeakForce);
  return m;
}

pm::ModelSpec single_phase_model_spec(const LatticeMaterial& m, pm::RegionPtr shape) {
  validate(m);
  pm::ModelSpec spec;
  spec.specimen.lattice = m.lattice;
  spec.specimen.r0 = m.r0;
  spec.specimen.thickness = pm::lattice_dim(m.lattice) == 2 ? m.thickness : 0.0;
  spec.specimen.shape = std::move(shape);
  spec.specimen.base_phase = m.bond.phase_a;
  spec.phases = {{m.bond.phase_a, m.density}};
  pm::BondTypeSpec b = m.bond;
  b.phase_b = b.phase_a;
  spec.bond_types = {b};
  return spec;
}

} // namespace bridge
