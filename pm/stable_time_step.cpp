#include "stable_time_step.hpp"

#include "errors.hpp"
#include <cmath>

namespace pm {

StableStep stable_time_step(const BondSlots& slots, const BondClassTable& classes,
                            const Particles& p, const std::vector<MotionClass>& motion,
                            double max_compression, double contact_stiffness) {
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
    for (int k = 0; k < slots.stride; ++k)
      ksum += k_min[slots.bond_class[slots.slot(i, k)]];
    const double w2 = 2.0 * ksum / motion[p.motion[i]].mass;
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
