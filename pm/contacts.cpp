#include "contacts.hpp"

#include "bond_forces.hpp" // kMinParallelItems
#include "errors.hpp"

#include <algorithm>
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
  if (!(settings_.friction >= 0) || !std::isfinite(settings_.friction))
    throw std::invalid_argument("the contact friction coefficient must be >= 0");
  if (!(settings_.tangential_ratio > 0 && settings_.tangential_ratio <= 1))
    throw std::invalid_argument("the contacts' tangential stiffness ratio must lie in (0, 1]");
  if (friction()) {
    k_t_ = settings_.tangential_ratio * settings_.law.stiffness;
    for (int d = 0; d < 3; ++d)
      shear_[d].assign(list_.size(), 0.0);
    shear_i_ = list_.pair_i();
    shear_j_ = list_.pair_j();
  }
}

double Contacts::add_forces(Particles& p, const BondSlots& slots, double dt) {
  active_ = 0;
  if (settings_.mode == ContactMode::Off)
    return 0.0;
  const bool rebuilt = list_.update(p, slots);
  if (friction())
    return (rebuilt ? carry_history_over() : 0.0) + add_frictional_forces(p, slots, dt);
  // Frictionless: the contact law alone.
  const std::uint32_t* pair_i = list_.pair_i().data();
  const std::uint32_t* pair_j = list_.pair_j().data();
  const std::uint32_t* pair_slot = list_.pair_slot().data();
  const double ra2 = settings_.law.activation * settings_.law.activation;
  const std::size_t np = list_.size();
  const int D = p.dim;
  // Each pair's F(r)/r and e = x_i - x_j are computed in parallel (flag and values per pair);
  // the forces fr e are then added serially in list order, so every particle's sum has a fixed
  // order: the result does not depend on the thread count. (fr and e are kept apart so that
  // the serial sum is the expression f += fr * e it has always been, with the same rounding.)
  active_flag_.resize(np);
  pair_fr_.resize(np);
  for (int d = 0; d < D; ++d)
    pair_force_[d].resize(np);
  std::uint8_t* const active = active_flag_.data();
  double* const frp = pair_fr_.data();
  double* const ep[3] = {pair_force_[0].data(), pair_force_[1].data(),
                         D == 3 ? pair_force_[2].data() : nullptr};
  const ContactLaw law = settings_.law;
#pragma omp parallel for schedule(static) if (np >= kMinParallelItems)
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = pair_i[k], j = pair_j[k];
    double e[3] = {0, 0, 0}, r2 = 0;
    for (int d = 0; d < D; ++d) {
      e[d] = p.x[d][i] - p.x[d][j];
      r2 += e[d] * e[d];
    }
    // Coincident particles (r = 0) have no direction; cannot happen with finite k_c and dt.
    const bool on = r2 < ra2 && r2 > 0.0 &&
                    (pair_slot[k] == kNoBondSlot || slots.bond_class[pair_slot[k]] == 0);
    active[k] = on;
    if (on) {
      const double r = std::sqrt(r2);
      frp[k] = law.force(r) / r;
      for (int d = 0; d < D; ++d)
        ep[d][k] = e[d];
    }
  }
  std::size_t count = 0;
  for (std::size_t k = 0; k < np; ++k) {
    if (!active[k])
      continue;
    const std::uint32_t i = pair_i[k], j = pair_j[k];
    const double fr = frp[k];
    for (int d = 0; d < D; ++d) {
      p.f[d][i] += fr * ep[d][k];
      p.f[d][j] -= fr * ep[d][k];
    }
    ++count;
  }
  active_ = count;
  return 0.0;
}

// Coulomb friction, per listed pair k (i < j), e = x_i - x_j, n = e / r, on an active pair:
//   1. xi (tangent to the previous normal) is turned into the current tangent plane keeping
//      its length: xi_r = |xi| P xi / |P xi|, P = 1 - n n^T (a pair that turned by 90 degrees
//      in one step loses its history);
//   2. trial: t = xi_r + P du, du = dt (v_i - v_j) with v = v(t + dt/2), the drift's velocity,
//      so du is exactly the step's relative displacement and xi the integrated tangential
//      relative displacement [m];
//   3. stick if k_t |t| <= mu F_n (xi = t), else slip: xi = t mu F_n / (k_t |t|);
//   4. F = F_n n - k_t xi on i, the opposite on j.
// Dissipation D of the step, booked for slipping pairs and pairs whose contact opened (xi
// dropped to 0; F_n -> 0 as r -> r_a, so little is left then): the spring's energy balance
// with the work the integrator does with the tangential force (trapezoid, as for the
// boundary work), D = -(F_t,old + F_t,new)/2 . du - (U_new - U_old), which is
//   D = k_t / 2 [(a + b) . du + |a|^2 - |b|^2],   a = xi before, b = xi after [J];
// for a pair sliding at constant mu F_n, D = mu F_n |du|. A sticking pair dissipates 0. The
// turn of step 1 is not energy-exact (a residual of k_t / 2 [(a - xi_r) . P du + (a.n)(du.n)],
// second order in the step's motion, left in the ledger's residual).
// Pairs are independent, so the history update runs in parallel; forces are applied and D
// summed serially in list order: the result does not depend on the thread count.
double Contacts::add_frictional_forces(Particles& p, const BondSlots& slots, double dt) {
  const std::uint32_t* pair_i = list_.pair_i().data();
  const std::uint32_t* pair_j = list_.pair_j().data();
  const std::uint32_t* pair_slot = list_.pair_slot().data();
  const ContactLaw law = settings_.law;
  const double ra2 = law.activation * law.activation, mu = settings_.friction, kt = k_t_;
  const std::size_t np = list_.size();
  const int D = p.dim;
  // flag per pair: 0 nothing to do, 1 touching (force and slip[k]), 2 opened (slip[k] only);
  // slip[k] and the pair force are written only where the flag says, and read only there.
  active_flag_.resize(np);
  slip_energy_.resize(np);
  for (int d = 0; d < D; ++d)
    pair_force_[d].resize(np);
  std::uint8_t* flag = active_flag_.data();
  double* slip = slip_energy_.data();
  double* xi[3] = {shear_[0].data(), shear_[1].data(), shear_[2].data()};
  double* fk[3] = {pair_force_[0].data(), pair_force_[1].data(), pair_force_[2].data()};
#pragma omp parallel for schedule(static) if (np >= kMinParallelItems)
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = pair_i[k], j = pair_j[k];
    double e[3] = {0, 0, 0}, a[3] = {0, 0, 0}, du[3] = {0, 0, 0}, r2 = 0, a2 = 0;
    for (int d = 0; d < D; ++d) {
      e[d] = p.x[d][i] - p.x[d][j];
      r2 += e[d] * e[d];
      a[d] = xi[d][k];
      a2 += a[d] * a[d];
    }
    const bool touching = r2 < ra2 && r2 > 0.0 &&
                          (pair_slot[k] == kNoBondSlot || slots.bond_class[pair_slot[k]] == 0);
    if (!touching && a2 == 0.0) { // most listed pairs: apart, no history
      flag[k] = 0;
      continue;
    }
    for (int d = 0; d < D; ++d)
      du[d] = dt * (p.v[d][i] - p.v[d][j]);
    if (!touching) { // the contact opened: the spring slips back to 0 (b = 0)
      double adu = 0;
      for (int d = 0; d < D; ++d) {
        adu += a[d] * du[d];
        xi[d][k] = 0.0;
      }
      slip[k] = 0.5 * kt * (adu + a2);
      flag[k] = 2;
      continue;
    }
    flag[k] = 1;
    slip[k] = 0.0;
    const double r = std::sqrt(r2), fn = law.force(r);
    double n[3] = {0, 0, 0}, an = 0, dun = 0;
    for (int d = 0; d < D; ++d) {
      n[d] = e[d] / r;
      an += a[d] * n[d];
      dun += du[d] * n[d];
    }
    double t[3] = {0, 0, 0}, ap2 = 0;
    for (int d = 0; d < D; ++d) {
      t[d] = a[d] - an * n[d];
      ap2 += t[d] * t[d];
    }
    const double turn = ap2 > 0.0 ? std::sqrt(a2 / ap2) : 0.0; // |a| / |P a|
    double t2 = 0;
    for (int d = 0; d < D; ++d) {
      t[d] = t[d] * turn + (du[d] - dun * n[d]);
      t2 += t[d] * t[d];
    }
    const double limit = mu * fn; // [N]
    double scale = 1.0;
    if (kt * kt * t2 > limit * limit) { // slip
      scale = limit / (kt * std::sqrt(t2));
      double s = 0, b2 = 0;
      for (int d = 0; d < D; ++d) {
        const double b = scale * t[d];
        s += (a[d] + b) * du[d];
        b2 += b * b;
      }
      slip[k] = 0.5 * kt * (s + a2 - b2);
    }
    for (int d = 0; d < D; ++d) {
      const double b = scale * t[d];
      xi[d][k] = b;
      fk[d][k] = fn * n[d] - kt * b;
    }
  }
  double dissipated = 0.0;
  for (std::size_t k = 0; k < np; ++k) {
    if (flag[k] == 0)
      continue;
    dissipated += slip[k]; // fixed order
    if (flag[k] != 1)
      continue;
    const std::uint32_t i = pair_i[k], j = pair_j[k];
    for (int d = 0; d < D; ++d) {
      p.f[d][i] += fk[d][k];
      p.f[d][j] -= fk[d][k];
    }
    ++active_;
  }
  return dissipated;
}

// The list was rebuilt: its pairs (and their order) may have changed. Each new pair takes the
// history of the same (i, j) in the old list; the rest start at 0. Both lists are sorted by
// (i, j), so this is a merge; lower_bound keeps it right should the order ever change. A pair
// with history cannot leave the list (it was closer than r_a one step ago, and the list holds
// every allowed pair within r_a + skin), but should one, its spring energy is booked as
// dissipated so the ledger still closes.
double Contacts::carry_history_over() {
  struct Old {
    std::uint64_t key;
    std::size_t k;
  };
  std::vector<Old> old;
  for (std::size_t k = 0; k < shear_i_.size(); ++k)
    if (shear_[0][k] != 0.0 || shear_[1][k] != 0.0 || shear_[2][k] != 0.0)
      old.push_back({std::uint64_t(shear_i_[k]) << 32 | shear_j_[k], k});
  const auto by_key = [](const Old& a, const Old& b) { return a.key < b.key; };
  if (!std::is_sorted(old.begin(), old.end(), by_key))
    std::sort(old.begin(), old.end(), by_key);
  const std::size_t np = list_.size();
  const std::vector<std::uint32_t>& pi = list_.pair_i();
  const std::vector<std::uint32_t>& pj = list_.pair_j();
  std::vector<double> fresh[3];
  for (int d = 0; d < 3; ++d)
    fresh[d].assign(np, 0.0);
  std::vector<std::uint8_t> taken(old.size(), 0);
  auto from = old.begin();
  std::uint64_t previous = 0;
  for (std::size_t k = 0; k < np && !old.empty(); ++k) {
    const std::uint64_t key = std::uint64_t(pi[k]) << 32 | pj[k];
    if (key < previous)
      from = old.begin(); // not ascending: search from the start
    previous = key;
    from = std::lower_bound(from, old.end(), Old{key, 0}, by_key);
    if (from != old.end() && from->key == key) {
      for (int d = 0; d < 3; ++d)
        fresh[d][k] = shear_[d][from->k];
      taken[std::size_t(from - old.begin())] = 1;
    }
  }
  double lost = 0.0;
  for (std::size_t q = 0; q < old.size(); ++q)
    if (!taken[q])
      for (int d = 0; d < 3; ++d)
        lost += 0.5 * k_t_ * shear_[d][old[q].k] * shear_[d][old[q].k];
  for (int d = 0; d < 3; ++d)
    shear_[d] = std::move(fresh[d]);
  shear_i_ = pi;
  shear_j_ = pj;
  return lost;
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
  // The shear springs (0 on every pair that is not in contact).
  if (friction())
    for (int d = 0; d < p.dim; ++d)
      for (double x : shear_[d])
        u += 0.5 * k_t_ * x * x;
  return u;
}

ContactsState Contacts::save() const {
  ContactsState s{list_.save(), active_, {}};
  for (int d = 0; d < 3; ++d)
    s.shear[d] = shear_[d];
  return s;
}

void Contacts::restore(const ContactsState& s) {
  const std::size_t np = s.list.pair_i.size();
  if (friction())
    for (int d = 0; d < 3; ++d)
      if (s.shear[d].size() != np)
        throw ModelError("the checkpoint holds no friction history for its " + std::to_string(np) +
                         " contact pairs, but this case has contact friction");
  list_.restore(s.list);
  active_ = std::size_t(s.active);
  if (friction()) {
    for (int d = 0; d < 3; ++d)
      shear_[d] = s.shear[d];
    shear_i_ = list_.pair_i();
    shear_j_ = list_.pair_j();
  }
}

} // namespace pm
