// The Verlet list of particle pairs that may be in contact, and how it is kept current.
//   paper mode:   candidates are all pairs within R of the initial configuration (paper,
//                 section 2);
//   dynamic mode: every pair is a candidate.
// The list holds the allowed pairs within activation + skin, i < j in ascending order, and
// is rebuilt from a cell list whenever some particle has moved more than skin / 2 since the
// build, so paper mode costs no more per step than dynamic mode although it has ~R^2
// candidates. Each listed pair carries the slot of its bond in i's row (or kNoBondSlot), so
// the force loop can skip pairs whose bond is intact.
#pragma once

#include <cstdint>
#include <vector>

#include "bond_slots.hpp"
#include "particles.hpp"

namespace pm {

inline constexpr std::uint32_t kNoBondSlot = ~0u;

// Everything a ContactPairList holds between steps (checkpoints; restored bitwise).
struct ContactPairListState {
  std::vector<std::uint32_t> candidate_start, candidate; // paper mode, from t = 0
  std::vector<std::uint32_t> pair_i, pair_j, pair_slot;
  std::vector<double> reference[3];
  std::uint64_t rebuilds = 0;
};

class ContactPairList {
public:
  ContactPairList() = default;
  // cutoff = activation + skin [m]; candidate_radius > 0 selects paper mode (pairs within R
  // at t = 0 only), 0 dynamic mode.
  ContactPairList(double cutoff, double skin, double candidate_radius, const Particles& p,
                  const BondSlots& slots);

  // Rebuilds the list if some particle moved more than skin / 2 since the last build.
  // Returns true if it did (the pairs, and their order, may have changed).
  bool update(const Particles& p, const BondSlots& slots);

  std::size_t size() const { return pair_i_.size(); }
  const std::vector<std::uint32_t>& pair_i() const { return pair_i_; }
  const std::vector<std::uint32_t>& pair_j() const { return pair_j_; }
  const std::vector<std::uint32_t>& pair_slot() const { return pair_slot_; }
  // Paper mode: pairs within R at t = 0; dynamic mode: 0 (every pair is a candidate).
  std::size_t candidate_pairs() const { return candidate_.size(); }
  std::size_t rebuilds() const { return rebuilds_; }

  ContactPairListState save() const;
  void restore(const ContactPairListState& s);

private:
  double cutoff_ = 0, skin_ = 0;
  bool paper_ = false;
  std::vector<std::uint32_t> candidate_start_, candidate_; // paper mode: CSR of j > i within R
  std::vector<std::uint32_t> pair_i_, pair_j_;             // i < j, sorted
  std::vector<std::uint32_t> pair_slot_; // slot of the bond i-j in i's row, or kNoBondSlot
  std::vector<double> reference_[3];     // positions at the last list build
  std::size_t rebuilds_ = 0;

  void build(const Particles& p, const BondSlots& slots);
  bool is_candidate(std::uint32_t i, std::uint32_t j) const;
  bool needs_rebuild(const Particles& p) const;
};

} // namespace pm
