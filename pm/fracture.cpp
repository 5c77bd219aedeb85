#include "fracture.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

#include "bond_forces.hpp"

namespace pm {

namespace {

// Marks hit[k * kBlock + l] for every slot of row k of block blk whose bond (i < j side) is
// longer than its break length: a pass over contiguous rows (bond_slots.hpp) that the
// compiler vectorises, so a block flagged by the kernel costs one cheap sweep, not a strided
// scalar scan of every slot. Returns the number of marked slots. The mark is a pre-filter with
// a 1e-12 margin (the vector loop may round r^2 differently, e.g. through FMA); the exact test
// below decides, with the expression it has always used.
constexpr double kMarkBelow = 1.0 - 1e-12;
std::size_t mark_overstretched(const BondSlots& slots, const BondClassTable& t, const Particles& p,
                               std::size_t blk, std::size_t m, std::vector<std::uint8_t>& hit) {
  const std::size_t i0 = blk * kBlock;
  const bool per_bond = !slots.break2.empty();
  const double* const x0 = p.x[0].data();
  const double* const x1 = p.x[1].data();
  const bool three_d = p.dim == 3;
  const double* const x2 = three_d ? p.x[2].data() : x0; // 2-D: not read
  const double* const b2c = t.break2.data();
  std::size_t marked = 0;
  for (int k = 0; k < slots.stride; ++k) {
    const std::size_t r = slots.row(blk, k);
    const std::uint32_t* const jn = slots.neighbour.data() + r;
    const std::uint8_t* const cn = slots.bond_class.data() + r;
    const double* const b2s = per_bond ? slots.break2.data() + r : nullptr;
    std::uint8_t* const h = hit.data() + std::size_t(k) * kBlock;
    std::size_t row_marked = 0;
#pragma omp simd reduction(+ : row_marked)
    for (std::size_t l = 0; l < m; ++l) {
      const std::size_t i = i0 + l;
      const std::uint32_t j = jn[l];
      const double dx = x0[i] - x0[j], dy = x1[i] - x1[j], dz = three_d ? x2[i] - x2[j] : 0.0;
      const double b2 = per_bond ? b2s[l] : b2c[cn[l]];
      const bool over = cn[l] != 0 && j > i && dx * dx + dy * dy + dz * dz > kMarkBelow * b2;
      h[l] = over;
      row_marked += over;
    }
    marked += row_marked;
  }
  return marked;
}

} // namespace

double break_overstretched_bonds(BondSlots& slots, const BondClassTable& t, const Particles& p,
                                 const std::vector<std::uint8_t>& over_break, double time,
                                 std::uint64_t step, std::vector<BreakEvent>& events) {
  const std::size_t n = p.size();
  const int S = slots.stride;
  double released = 0.0;
  std::vector<std::uint8_t> hit; // sized at the first flagged block: most steps have none
  for (std::size_t blk = 0; blk < over_break.size(); ++blk) {
    if (!over_break[blk])
      continue;
    hit.resize(kBlock * std::size_t(S));
    const std::size_t i0 = blk * kBlock, m = std::min(kBlock, n - i0);
    if (mark_overstretched(slots, t, p, blk, m, hit) == 0)
      continue;
    // The marked bonds in (i, k) order, as the events and the released-energy sum have always
    // been ordered. Breaking a bond clears its i < j slot and the partner's j > i slot, which
    // no other mark reads, so the marks taken before breaking are the marks a lazy scan sees.
    for (std::size_t l = 0; l < m; ++l)
      for (int k = 0; k < S; ++k) {
        if (!hit[std::size_t(k) * kBlock + l])
          continue;
        const std::size_t i = i0 + l;
        const std::size_t s = slots.slot(i, k);
        const int c = slots.bond_class[s];
        const std::uint32_t j = slots.neighbour[s];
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
        // The bond's own rest length s r_c and energy w s^2 (U_c(r/s) - U_c(r_c))
        // (bond_slots.hpp).
        const double sc = slots.scale(s);
        e.stretch = r / (sc * t.classes[c].rest_length);
        e.energy = slots.weight(s) * sc * sc * (t.classes[c].law.potential(r / sc) - t.u_rest[c]);
        released += e.energy;
        events.push_back(e);
      }
  }
  return released;
}

} // namespace pm
