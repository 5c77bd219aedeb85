#include "bond_properties.hpp"

namespace bridge {

BondProperties bond_properties(const ShellLaw& s) {
  const pm::PowerLaw& law = s.law;
  BondProperties b;
  b.p = law.p;
  b.q = law.q;
  b.G = law.G;
  b.H = law.H;
  b.rest_length = s.rest_length;
  b.k = law.stiffness(s.rest_length);
  b.peak_distance = law.peak_distance();
  b.peak_strain = b.peak_distance / s.rest_length - 1.0;
  b.peak_force = law.peak_force();
  b.well_depth = law.well_depth();
  b.break_length = s.break_length;
  b.break_stretch = s.break_length / s.rest_length - 1.0;
  b.break_energy = s.break_length >= 1e150
                       ? b.well_depth
                       : law.potential(s.break_length) - law.potential(s.rest_length);
  b.compression_stiffening = law.stiffness(0.9 * s.rest_length) / b.k;
  return b;
}

} // namespace bridge
