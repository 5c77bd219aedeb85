#include "contacts.hpp"

#include "bond_forces.hpp" // kMinParallelItems

#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace pm {

Contacts::Contacts(const ContactSettings& settings, const Particles& p, const BondSlots& slots)
    : settings_(settings) {
  if (settings_.mode == ContactMode::Off)
    return;
  if (!(settings_.law.activation > 0) || !(settings_.law.stiffness > 0))
    throw std::invalid_argument("contacts need a positive activation distance and stiffness");
  if (!(settings_.skin > 0))
    throw std::invalid_argument("contacts need a positive Verlet skin");
  const bool paper = settings_.mode == ContactMode::Paper;
  if (paper && !(settings_.candidate_radius >= settings_.law.activation))
    throw std::invalid_argument("paper-mode contacts need candidate radius R >= activation r1");
  list_ = ContactPairList(settings_.law.activation + settings_.skin, settings_.skin,
                          paper ? settings_.candidate_radius : 0.0, p, slots);
}

void Contacts::add_forces(Particles& p, const BondSlots& slots) {
  active_ = 0;
  if (settings_.mode == ContactMode::Off)
    return;
  list_.update(p, slots);
  const std::uint32_t* pair_i = list_.pair_i().data();
  const std::uint32_t* pair_j = list_.pair_j().data();
  const std::uint32_t* pair_slot = list_.pair_slot().data();
  const double ra2 = settings_.law.activation * settings_.law.activation;
  const std::size_t np = list_.size();
  const int D = p.dim;
  // Detect active pairs in parallel (flag per pair), apply them serially in list order.
  std::vector<std::uint8_t> active(np, 0);
#pragma omp parallel for schedule(static) if (np >= kMinParallelItems)
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = pair_i[k], j = pair_j[k];
    double r2 = 0;
    for (int d = 0; d < D; ++d) {
      const double e = p.x[d][i] - p.x[d][j];
      r2 += e * e;
    }
    active[k] = r2 < ra2 && (pair_slot[k] == kNoBondSlot || slots.bond_class[pair_slot[k]] == 0);
  }
  for (std::size_t k = 0; k < np; ++k) {
    if (!active[k])
      continue;
    const std::uint32_t i = pair_i[k], j = pair_j[k];
    double e[3] = {0, 0, 0}, r2 = 0;
    for (int d = 0; d < D; ++d) {
      e[d] = p.x[d][i] - p.x[d][j];
      r2 += e[d] * e[d];
    }
    const double r = std::sqrt(r2);
    if (r == 0.0)
      continue; // coincident: no direction; cannot happen with finite k_c and dt
    const double fr = settings_.law.force(r) / r;
    for (int d = 0; d < D; ++d) {
      p.f[d][i] += fr * e[d];
      p.f[d][j] -= fr * e[d];
    }
    ++active_;
  }
}

double Contacts::energy(const Particles& p, const BondSlots& slots) const {
  if (settings_.mode == ContactMode::Off)
    return 0.0;
  const std::vector<std::uint32_t>& pi = list_.pair_i();
  const std::vector<std::uint32_t>& pj = list_.pair_j();
  const std::vector<std::uint32_t>& ps = list_.pair_slot();
  double u = 0.0;
  for (std::size_t k = 0; k < pi.size(); ++k) {
    if (ps[k] != kNoBondSlot && slots.bond_class[ps[k]] != 0)
      continue;
    double r2 = 0;
    for (int d = 0; d < p.dim; ++d) {
      const double e = p.x[d][pi[k]] - p.x[d][pj[k]];
      r2 += e * e;
    }
    u += settings_.law.potential(std::sqrt(r2));
  }
  return u;
}

ContactsState Contacts::save() const {
  return ContactsState{list_.save(), active_};
}

void Contacts::restore(const ContactsState& s) {
  list_.restore(s.list);
  active_ = std::size_t(s.active);
}

} // namespace pm
