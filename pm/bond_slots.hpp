// Bond topology as fixed-width neighbour slots (ELL layout): particle i owns `stride` slots.
// Every bond appears in the slots of both its particles, so a particle's force is a gather
// over its own slots: deterministic for any thread count.
//
// Storage is blocked slot-major ("SELL-256"): particles are grouped in blocks of
// kSlotBlock = 256, and within a block the slots are stored slot by slot,
//     slot(i, k) = (i / 256) * 256 * stride + k * 256 + i % 256,
// so the force kernel, which runs over the 256 particles of a block for one slot k at a
// time, reads neighbour and bond_class with contiguous vector loads instead of strided
// gathers. The arrays are padded to whole blocks (padding: neighbour 0, class 0). Always
// address slots through slot(i, k); never assume i * stride + k.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pm {

// Particles per slot block; the bond kernel's block (kBlock in bond_forces.hpp) is the same.
inline constexpr std::size_t kSlotBlock = 256;

struct BondSlots {
  int stride = 0;                          // 6 (hex2d), 8 (bcc nearest only), 14 (bcc)
  std::vector<std::uint32_t> neighbour;    // partner particle; the particle itself if empty
  std::vector<std::uint8_t> bond_class;    // 0: no bond (empty or broken); else class id
  std::vector<std::uint8_t> initial_count; // bonds each particle had at t = 0
  // Per-bond squared break lengths [m^2], same layout as the slots, when the case gives
  // strength disorder (pm/heterogeneity.hpp); empty: every bond breaks at its class's length.
  // The class's length is then the smallest of its bonds', so the kernel's per-block flag
  // stays a safe pre-filter and fracture applies the bond's own length.
  std::vector<double> break2;
  // Per-bond rest-length scale s = r_rest(bond) / r_rest(class), same layout (padding 1), when
  // the sites are perturbed ([heterogeneity] site_jitter); empty: s = 1 for every bond. The
  // bond's law is its class's scaled, F_b(r) = s F_c(r / s): zero at s r_c, the same
  // stiffness at rest, peak force s F_peak at s r_peak; U_b(r) = s^2 U_c(r / s). In the
  // kernel this is one multiply, F_b(r)/r = F_c(rho)/rho with 1/rho = s / r.
  std::vector<double> rest_scale;
  double scale(std::size_t s) const { return rest_scale.empty() ? 1.0 : rest_scale[s]; }
  // Per-bond stiffness weight w, same layout (padding 1), for disordered networks whose bonds
  // carry their own stiffness; empty: w = 1 for every bond. With s, the bond's law is
  //   F_b(r) = w s F_c(r / s):
  // zero at s r_c, stiffness w k_c at rest, peak force w s F_peak at s r_peak, break length
  // s r_break (breaking is by length, so w does not move it), and
  //   U_b(r) - U_b(s r_c) = w s^2 (U_c(r / s) - U_c(r_c)).
  // In the kernel this is one more multiply: F_b(r)/r = w F_c(rho)/rho, 1/rho = s / r.
  std::vector<double> stiffness_scale;
  double weight(std::size_t s) const { return stiffness_scale.empty() ? 1.0 : stiffness_scale[s]; }

  std::size_t slot(std::size_t i, int k) const {
    return (i / kSlotBlock) * (kSlotBlock * stride) + std::size_t(k) * kSlotBlock + i % kSlotBlock;
  }
  // First slot of row k of block b: the slots of particles b*256 .. b*256+255 for slot k.
  std::size_t row(std::size_t b, int k) const {
    return b * (kSlotBlock * stride) + std::size_t(k) * kSlotBlock;
  }
  // Length of the slot arrays for n particles: padded to whole blocks.
  std::size_t storage_size(std::size_t n) const {
    return (n + kSlotBlock - 1) / kSlotBlock * kSlotBlock * std::size_t(stride);
  }
  // n particles with `slots_per_particle` empty slots each (neighbour = the particle itself).
  void resize(std::size_t n, int slots_per_particle) {
    stride = slots_per_particle;
    neighbour.assign(storage_size(n), 0);
    bond_class.assign(storage_size(n), 0);
    initial_count.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < stride; ++k)
        neighbour[slot(i, k)] = std::uint32_t(i);
  }
  bool intact(std::size_t s) const { return bond_class[s] != 0; }

  // The slot of particle j that holds the bond to i (stride is small, linear search).
  std::size_t partner_slot(std::size_t i, std::size_t j) const {
    for (int k = 0; k < stride; ++k)
      if (neighbour[slot(j, k)] == i && bond_class[slot(j, k)] != 0)
        return slot(j, k);
    return static_cast<std::size_t>(-1);
  }
  int intact_count(std::size_t i) const {
    int c = 0;
    for (int k = 0; k < stride; ++k)
      c += bond_class[slot(i, k)] != 0;
    return c;
  }
  // Fraction of particle i's initial bonds that are broken (0 for an isolated particle).
  double damage(std::size_t i) const {
    const int n0 = initial_count[i];
    return n0 == 0 ? 0.0 : double(n0 - intact_count(i)) / n0;
  }
};

} // namespace pm
