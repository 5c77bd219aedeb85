// Anti-interpenetration contacts between particles that are not (or no longer) bonded.
//   paper mode:   candidates are all pairs within R of the initial configuration (paper,
//                 section 2); a candidate repels once closer than the activation distance.
//   dynamic mode: every pair may come into contact.
// Both modes evaluate a Verlet list of the allowed pairs within activation + skin, rebuilt
// from a cell list whenever some particle has moved more than skin / 2 since the build, so
// paper mode costs no more per step than dynamic mode although it has ~R^2 candidates.
// Pairs whose bond is intact are skipped; broken bonds therefore turn into contacts.
#pragma once

#include <cstdint>
#include <vector>

#include "bond_slots.hpp"
#include "contact_law.hpp"
#include "particles.hpp"

namespace pm {

enum class ContactMode { Off, Paper, Dynamic };

struct ContactSettings {
  ContactMode mode = ContactMode::Off;
  ContactLaw law;              // activation r_a [m] and stiffness k_c [N/m]
  double candidate_radius = 0; // paper mode R [m]
  double skin = 0;             // Verlet skin [m]
};

// Everything a Contacts object holds between steps (checkpoints; restored bitwise).
struct ContactsState {
  std::vector<std::uint32_t> candidate_start, candidate; // paper mode, from t = 0
  std::vector<std::uint32_t> pair_i, pair_j, pair_slot;
  std::vector<double> reference[3];
  std::uint64_t active = 0, rebuilds = 0;
};

class Contacts {
public:
  Contacts() = default;
  Contacts(const ContactSettings& settings, const Particles& p, const BondSlots& slots);

  // Adds contact forces to p.f (deterministic: pairs applied in list order).
  void add_forces(Particles& p, const BondSlots& slots);
  // Potential energy of the active contacts [J].
  double energy(const Particles& p, const BondSlots& slots) const;

  const ContactSettings& settings() const { return settings_; }
  // Paper mode: pairs within R at t = 0; dynamic mode: 0 (every pair is a candidate).
  std::size_t candidate_pairs() const { return candidate_.size(); }
  std::size_t listed_pairs() const { return pair_i_.size(); }
  std::size_t active_pairs() const { return active_; }
  std::size_t rebuilds() const { return rebuilds_; }

  ContactsState save() const;
  void restore(const ContactsState& s);

private:
  ContactSettings settings_;
  std::vector<std::uint32_t> candidate_start_, candidate_; // paper mode: CSR of j > i within R
  std::vector<std::uint32_t> pair_i_, pair_j_;             // Verlet list, i < j, sorted
  std::vector<std::uint32_t> pair_slot_; // slot of the bond i-j in i's row, or ~0u
  std::vector<double> reference_[3];     // positions at the last list build (dynamic)
  std::size_t active_ = 0;
  std::size_t rebuilds_ = 0;

  void build_pairs(const Particles& p, const BondSlots& slots);
  bool is_candidate(std::uint32_t i, std::uint32_t j) const;
  bool needs_rebuild(const Particles& p) const;
};

} // namespace pm
