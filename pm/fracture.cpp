#include "fracture.hpp"

#include <cmath>

#include "bond_forces.hpp"

namespace pm {

double break_overstretched_bonds(BondSlots& slots, const BondClassTable& t, const Particles& p,
                                 const std::vector<std::uint8_t>& over_break, double time,
                                 std::uint64_t step, std::vector<BreakEvent>& events) {
  const std::size_t n = p.size();
  const int S = slots.stride;
  double released = 0.0;
  for (std::size_t blk = 0; blk < over_break.size(); ++blk) {
    if (!over_break[blk])
      continue;
    for (std::size_t i = blk * kBlock; i < std::min(n, (blk + 1) * kBlock); ++i)
      for (int k = 0; k < S; ++k) {
        const std::size_t s = slots.slot(i, k);
        const int c = slots.bond_class[s];
        const std::uint32_t j = slots.neighbour[s];
        if (c == 0 || j < i)
          continue;
        Vec3 d{0, 0, 0};
        for (int a = 0; a < p.dim; ++a)
          d[a] = p.x[a][i] - p.x[a][j];
        const double r2 = dot(d, d);
        if (!(r2 > (slots.break2.empty() ? t.break2[c] : slots.break2[s])))
          continue;
        const std::size_t ps = slots.partner_slot(i, j);
        slots.bond_class[s] = 0;
        if (ps != std::size_t(-1))
          slots.bond_class[ps] = 0;
        const double r = std::sqrt(r2);
        BreakEvent e;
        e.time = time;
        e.step = step;
        e.i = std::uint32_t(i);
        e.j = j;
        e.slot = std::uint32_t(k);
        e.bond_class = std::uint8_t(c);
        e.midpoint = 0.5 * (p.position(i) + p.position(j));
        // The bond's own rest length s r_c and energy s^2 (U_c(r/s) - U_c(r_c)) (bond_slots.hpp).
        const double sc = slots.scale(s);
        e.stretch = r / (sc * t.classes[c].rest_length);
        e.energy = sc * sc * (t.classes[c].law.potential(r / sc) - t.u_rest[c]);
        released += e.energy;
        events.push_back(e);
      }
  }
  return released;
}

} // namespace pm
