// Anti-interpenetration contacts between particles that are not (or no longer) bonded.
//   paper mode:   candidates are all pairs within R of the initial configuration (paper,
//                 section 2); a candidate repels once closer than the activation distance.
//   dynamic mode: every pair may come into contact.
// Which pairs are looked at is the Verlet list's business (contact_pair_list.hpp); this file
// holds the contact law's forces and energy. Pairs whose bond is intact are skipped; broken
// bonds therefore turn into contacts.
#pragma once

#include <cstdint>
#include <vector>

#include "bond_slots.hpp"
#include "contact_law.hpp"
#include "contact_pair_list.hpp"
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
  ContactPairListState list;
  std::uint64_t active = 0;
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
  std::size_t candidate_pairs() const { return list_.candidate_pairs(); }
  std::size_t listed_pairs() const { return list_.size(); }
  std::size_t active_pairs() const { return active_; }
  std::size_t rebuilds() const { return list_.rebuilds(); }

  ContactsState save() const;
  void restore(const ContactsState& s);

private:
  ContactSettings settings_;
  ContactPairList list_;
  std::size_t active_ = 0;
};

} // namespace pm
