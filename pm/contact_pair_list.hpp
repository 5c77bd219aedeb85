// The Verlet list of particle pairs that may be in contact, and how it is kept current.
//   paper mode:   candidates are all pairs within R of the initial configuration (paper,
//                 section 2);
//   dynamic mode: every pair is a candidate.
// The list holds the allowed pairs i < j in ascending order, and each listed pair carries the
// slot of its bond in i's row (or kNoBondSlot), so the force loop can skip pairs whose bond is
// intact.
//
// Upkeep in proportion to what moves. Every particle has a reference position x_ref; the
// invariant is: an allowed pair that is not listed has |x_ref_i - x_ref_j| > c = r_a + skin.
// A particle that has moved more than skin / 2 from its reference (a "mover") gets a new
// reference (its position now) and its pairs are searched again against everyone's
// reference; pairs among non-movers are kept. Then every unlisted pair has
// |x_i - x_j| >= |x_ref_i - x_ref_j| - |x_i - x_ref_i| - |x_j - x_ref_j| > c - skin = r_a:
// every pair within activation is listed. The search structure is a hash grid of the
// references (cells of edge 2c: 2^dim cells per search), in which a mover is refiled in O(1)
// (so it never goes stale); the whole list is rebuilt only when more than max_mover_fraction
// of the particles move at once. Listed
// pairs are sorted (i, j), so contact forces are summed in a fixed order: which extra pairs
// beyond activation are listed depends on the upkeep, the forces do not.
#pragma once

#include <array>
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
  // Origin of the reference cell list [m] (3 values; empty in checkpoints written before the
  // partial updates: the next update then rebuilds the whole list).
  std::vector<double> cell_origin;
  std::uint64_t rebuilds = 0;      // list updates (full or partial)
  std::uint64_t full_rebuilds = 0; // of which full
  std::uint64_t movers = 0;        // particles re-searched by the partial updates
};

class ContactPairList {
public:
  // Default share of movers above which the whole list is rebuilt (a full rebuild searches
  // every particle once, j > i; a partial one searches each mover and merges).
  static constexpr double kDefaultMaxMoverFraction = 0.5;

  ContactPairList() = default;
  // cutoff = activation + skin [m]; candidate_radius > 0 selects paper mode (pairs within R
  // at t = 0 only), 0 dynamic mode. max_mover_fraction = 0 rebuilds the whole list whenever
  // something moved more than skin / 2 (the upkeep before partial updates; tests).
  ContactPairList(double cutoff, double skin, double candidate_radius, const Particles& p,
                  const BondSlots& slots, double max_mover_fraction = kDefaultMaxMoverFraction);

  // Updates the list if some particle moved more than skin / 2 since its reference.
  // Returns true if it did (the pairs, and their order, may have changed).
  bool update(const Particles& p, const BondSlots& slots);

  std::size_t size() const { return pair_i_.size(); }
  const std::vector<std::uint32_t>& pair_i() const { return pair_i_; }
  const std::vector<std::uint32_t>& pair_j() const { return pair_j_; }
  const std::vector<std::uint32_t>& pair_slot() const { return pair_slot_; }
  // Paper mode: pairs within R at t = 0; dynamic mode: 0 (every pair is a candidate).
  std::size_t candidate_pairs() const { return candidate_.size(); }
  // Updates that changed the list (full or partial), full rebuilds among them, and the
  // particles re-searched by the partial ones.
  std::size_t rebuilds() const { return rebuilds_; }
  std::size_t full_rebuilds() const { return full_rebuilds_; }
  std::size_t movers_searched() const { return movers_; }

  ContactPairListState save() const;
  void restore(const ContactPairListState& s);

private:
  double cutoff_ = 0, skin_ = 0, max_mover_fraction_ = kDefaultMaxMoverFraction;
  bool paper_ = false;
  std::vector<std::uint32_t> candidate_start_, candidate_; // paper mode: CSR of j > i within R
  std::vector<std::uint32_t> pair_i_, pair_j_;             // i < j, sorted
  std::vector<std::uint32_t> pair_slot_; // slot of the bond i-j in i's row, or kNoBondSlot
  std::vector<double> reference_[3];     // each particle's position at its last search
  std::vector<double> cell_origin_;      // 3 values, or empty: no cell list yet
  std::size_t rebuilds_ = 0, full_rebuilds_ = 0, movers_ = 0;

  // Derived from reference_ and cell_origin_ (not saved; rebuilt after a restore): the
  // reference cell list as a hash grid. Open addressing on the cell key (table_,
  // power-of-two size, load <= 1/2), each cell the head of a chain of its particles
  // (chain_next_). The order within a chain depends on the history, the search's result
  // (a set, sorted afterwards) does not.
  struct Cell {
    std::uint64_t key;  // packed cell coordinates, or kEmptyCell
    std::uint32_t head; // first particle of the cell's chain, or kEndOfChain
  };
  std::vector<Cell> table_; // one entry per slot: a look-up touches one cache line
  std::size_t table_used_ = 0;
  std::vector<std::uint32_t> chain_next_;
  std::vector<std::uint64_t> particle_cell_; // the key each particle is filed under
  bool cells_current_ = false;
  // Scratch, kept to avoid reallocating every step.
  std::vector<std::uint8_t> is_mover_;
  std::vector<std::uint32_t> mover_list_;

  void build(const Particles& p, const BondSlots& slots);
  void partial_update(const Particles& p, const BondSlots& slots);
  void build_table(std::size_t n);
  std::size_t find_cell(std::uint64_t key) const;
  void file_particle(std::uint32_t i);
  void unfile_particle(std::uint32_t i);
  void emit_pairs(const std::vector<std::uint64_t>& packed, const BondSlots& slots,
                  std::vector<std::uint32_t>& pi, std::vector<std::uint32_t>& pj,
                  std::vector<std::uint32_t>& ps) const;
  std::uint64_t cell_key(std::uint32_t i) const;
  template <class F> void search(std::uint32_t i, int dim, F&& f) const;
  bool is_candidate(std::uint32_t i, std::uint32_t j) const;
  bool allowed(std::uint32_t i, std::uint32_t j) const { return !paper_ || is_candidate(i, j); }
  std::size_t find_movers(const Particles& p);
};

} // namespace pm
