// Bond topology as fixed-width neighbour slots (ELL layout): particle i owns slots
// [i*stride, (i+1)*stride). Every bond appears in the slots of both its particles, so a
// particle's force is a gather over its own slots: deterministic for any thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pm {

struct BondSlots {
  int stride = 0;                        // 6 (hex2d), 8 (bcc nearest only), 14 (bcc)
  std::vector<std::uint32_t> neighbour;  // partner particle; the particle itself if empty
  std::vector<std::uint8_t> bond_class;  // 0: no bond (empty or broken); else class id
  std::vector<std::uint8_t> initial_count; // bonds each particle had at t = 0

  std::size_t slot(std::size_t i, int k) const { return i * stride + k; }
  bool intact(std::size_t s) const { return bond_class[s] != 0; }

  // The slot of particle j that holds the bond to i (stride is small, linear search).
  std::size_t partner_slot(std::size_t i, std::size_t j) const {
    for (int k = 0; k < stride; ++k)
      if (neighbour[slot(j, k)] == i && bond_class[slot(j, k)] != 0) return slot(j, k);
    return static_cast<std::size_t>(-1);
  }
  int intact_count(std::size_t i) const {
    int c = 0;
    for (int k = 0; k < stride; ++k) c += bond_class[slot(i, k)] != 0;
    return c;
  }
  // Fraction of particle i's initial bonds that are broken (0 for an isolated particle).
  double damage(std::size_t i) const {
    const int n0 = initial_count[i];
    return n0 == 0 ? 0.0 : double(n0 - intact_count(i)) / n0;
  }
};

} // namespace pm
