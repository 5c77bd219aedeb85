// Anti-interpenetration contacts between particles that are not (or no longer) bonded.
//   paper mode:   candidates are all pairs within R of the initial configuration (paper,
//                 section 2); a candidate repels once closer than the activation distance.
//   dynamic mode: every pair may come into contact.
// Which pairs are looked at is the Verlet list's business (contact_pair_list.hpp); this file
// holds the contact law's forces and energy. Pairs whose bond is intact are skipped; broken
// bonds therefore turn into contacts.
//
// Optional Coulomb friction (friction = mu > 0): each active pair carries a tangential
// elastic displacement xi (the shear spring's history), F_t = -k_t xi on i (+k_t xi on j),
// capped at mu F_n (the contact slips). The slip's dissipation is returned per step for the
// ledger; k_t |xi|^2 / 2 is part of the contact energy. doc/model.md gives the algorithm.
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
  double friction = 0;         // Coulomb coefficient mu >= 0 (0: frictionless, no history)
  double tangential_ratio = 1; // k_t / k_c in (0, 1] (doc/case_file.md says why 1)
};

// Everything a Contacts object holds between steps (checkpoints; restored bitwise).
struct ContactsState {
  ContactPairListState list;
  std::uint64_t active = 0;
  // Friction: xi of each listed pair, aligned with list.pair_i [m]; empty when mu = 0.
  std::vector<double> shear[3];
};

class Contacts {
public:
  Contacts() = default;
  Contacts(const ContactSettings& settings, const Particles& p, const BondSlots& slots);

  // Adds contact forces to p.f (deterministic: pairs applied in list order). With friction,
  // advances the shear history by dt with the velocities in p.v (the drift's v(t + dt/2)
  // inside a step; dt = 0 evaluates the forces without moving the history) and returns the
  // energy the step's slips dissipated [J]; 0 without friction.
  double add_forces(Particles& p, const BondSlots& slots, double dt);
  // Potential energy of the active contacts [J], with k_t |xi|^2 / 2 of the shear springs.
  double energy(const Particles& p, const BondSlots& slots) const;

  const ContactSettings& settings() const { return settings_; }
  // Paper mode: pairs within R at t = 0; dynamic mode: 0 (every pair is a candidate).
  std::size_t candidate_pairs() const { return list_.candidate_pairs(); }
  std::size_t listed_pairs() const { return list_.size(); }
  std::size_t active_pairs() const { return active_; }
  std::size_t rebuilds() const { return list_.rebuilds(); }
  bool friction() const { return settings_.mode != ContactMode::Off && settings_.friction > 0; }
  double tangential_stiffness() const { return k_t_; } // k_t [N/m] (0 without friction)
  // The shear history xi (dimension d) of the listed pairs, aligned with the list [m].
  const std::vector<double>& shear(int d) const { return shear_[d]; }
  const ContactPairList& list() const { return list_; }

  ContactsState save() const;
  void restore(const ContactsState& s);

private:
  ContactSettings settings_;
  ContactPairList list_;
  std::size_t active_ = 0;
  // Friction only: k_t, the history aligned with the list, the list's (i, j) it is aligned
  // with (kept to carry xi over a rebuild), and the slip energies of the step.
  double k_t_ = 0;
  std::vector<double> shear_[3];
  std::vector<std::uint32_t> shear_i_, shear_j_;
  std::vector<double> slip_energy_;
  // Per-step scratch, per listed pair (not state): its force on i (friction) or e = x_i - x_j
  // and F(r)/r (frictionless), and whether it acts.
  std::vector<double> pair_force_[3], pair_fr_;
  std::vector<std::uint8_t> active_flag_;

  double add_frictional_forces(Particles& p, const BondSlots& slots, double dt);
  double carry_history_over(); // after a rebuild; returns the energy of pairs that left
};

} // namespace pm
