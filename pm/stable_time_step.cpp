#include "stable_time_step.hpp"

#include "errors.hpp"
#include <cmath>

namespace pm {

StableStep stable_time_step(const BondSlots& slots, const BondClassTable& classes,
                            const Particles& p, const std::vector<MotionClass>& motion,
                            const std::vector<double>& mass_scale, double max_compression,
                            double contact_stiffness) {
  if (!(max_compression >= 0 && max_compression < 1))
    throw ModelError("max_compression must lie in [0, 1)");
  std::vector<double> k_min(classes.size(), 0.0);
  for (std::size_t c = 1; c < classes.size(); ++c) {
    const BondClass& b = classes.classes[c];
    k_min[c] = b.law.stiffness((1.0 - max_compression) * b.rest_length);
  }
  StableStep out;
  out.max_compression = max_compression;
  double w2_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double ksum = contact_stiffness;
    // A bond of scales (s, w) has stiffness w k_c(r / s) (bond_slots.hpp): at its own r_min
    // = (1 - max_compression) s r_c that is w k_c(r_min of the class).
    for (int k = 0; k < slots.stride; ++k) {
      const std::size_t s = slots.slot(i, k);
      ksum += slots.weight(s) * k_min[slots.bond_class[s]];
    }
    const double m = motion[p.motion[i]].mass * (mass_scale.empty() ? 1.0 : mass_scale[i]);
    const double w2 = 2.0 * ksum / m;
    if (w2 > w2_max) {
      w2_max = w2;
      out.limiting_particle = std::uint32_t(i);
    }
  }
  if (!(w2_max > 0))
    throw ModelError("no bonds or contacts: the stable time step is unbounded");
  out.omega_max = std::sqrt(w2_max);
  out.bound = 2.0 / out.omega_max;
  return out;
}

} // namespace pm
