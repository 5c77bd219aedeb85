#include "contacts.hpp"

#include "bond_forces.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pm {
namespace {

// Bins particles into cubic cells of edge >= cutoff and calls emit(i, j) for every pair
// i < j closer than cutoff, in ascending (i, j) order.
template <class Emit> void for_pairs_within(const Particles& p, double cutoff, Emit&& emit) {
  const std::size_t n = p.size();
  if (n == 0)
    return;
  const int D = p.dim;
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  for (int d = 0; d < D; ++d) {
    lo[d] = *std::min_element(p.x[d].begin(), p.x[d].end());
    hi[d] = *std::max_element(p.x[d].begin(), p.x[d].end());
  }
  std::array<long, 3> nc{1, 1, 1};
  // Cell counts and indices are computed in double and clamped before the cast: a state
  // that blew up (inf, NaN or 1e300 positions, before the run's guard stops it, or read from
  // a damaged checkpoint) must not overflow the conversion (UB; found by fuzz_checkpoint).
  for (int d = 0; d < D; ++d) {
    const double cells = (hi[d] - lo[d]) / cutoff;
    nc[d] = cells >= 1 ? long(std::min(cells, 1e9)) : 1L; // NaN: 1
  }
  const double total = double(nc[0]) * double(nc[1]) * double(nc[2]);
  if (total > 4.0 * double(n) + 64) { // keep the cell array O(n) for sparse clouds
    const double scale = std::pow(total / (4.0 * double(n) + 64), 1.0 / D);
    for (int d = 0; d < D; ++d)
      nc[d] = std::max(1L, long(double(nc[d]) / scale));
  }
  auto cell_of = [&](std::size_t i, int d) {
    const double w = (hi[d] - lo[d]) / double(nc[d]);
    const double c = w > 0 ? (p.x[d][i] - lo[d]) / w : 0.0;
    return c > 0 ? long(std::min(c, double(nc[d] - 1))) : 0L; // NaN: 0
  };
  const std::size_t ncells = std::size_t(nc[0] * nc[1] * nc[2]);
  std::vector<std::uint32_t> start(ncells + 1, 0), members(n);
  std::vector<std::uint32_t> cell(n);
  for (std::size_t i = 0; i < n; ++i) {
    long c = 0;
    for (int d = D - 1; d >= 0; --d)
      c = c * nc[d] + cell_of(i, d);
    cell[i] = std::uint32_t(c);
    ++start[c + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c)
    start[c + 1] += start[c];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      members[fill[cell[i]]++] = std::uint32_t(i);
  }
  const double cut2 = cutoff * cutoff;
  std::vector<std::uint32_t> found;
  for (std::size_t i = 0; i < n; ++i) {
    const long ci[3] = {cell_of(i, 0), D > 1 ? cell_of(i, 1) : 0, D > 2 ? cell_of(i, 2) : 0};
    found.clear();
    for (long dz = (D > 2 ? -1 : 0); dz <= (D > 2 ? 1 : 0); ++dz)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dx = -1; dx <= 1; ++dx) {
          const long c0 = ci[0] + dx, c1 = ci[1] + dy, c2 = ci[2] + dz;
          if (c0 < 0 || c1 < 0 || c2 < 0 || c0 >= nc[0] || c1 >= nc[1] || c2 >= nc[2])
            continue;
          const std::size_t c = std::size_t((c2 * nc[1] + c1) * nc[0] + c0);
          for (std::uint32_t m = start[c]; m < start[c + 1]; ++m) {
            const std::uint32_t j = members[m];
            if (j <= i)
              continue;
            double r2 = 0;
            for (int d = 0; d < D; ++d) {
              const double e = p.x[d][i] - p.x[d][j];
              r2 += e * e;
            }
            if (r2 <= cut2)
              found.push_back(j);
          }
        }
    std::sort(found.begin(), found.end());
    for (std::uint32_t j : found)
      emit(std::uint32_t(i), j);
  }
}

constexpr std::uint32_t kNoSlot = ~0u;

} // namespace

Contacts::Contacts(const ContactSettings& settings, const Particles& p, const BondSlots& slots)
    : settings_(settings) {
  if (settings_.mode == ContactMode::Off)
    return;
  if (!(settings_.law.activation > 0) || !(settings_.law.stiffness > 0))
    throw std::invalid_argument("contacts need a positive activation distance and stiffness");
  if (!(settings_.skin > 0))
    throw std::invalid_argument("contacts need a positive Verlet skin");
  if (settings_.mode == ContactMode::Paper) {
    if (!(settings_.candidate_radius >= settings_.law.activation))
      throw std::invalid_argument("paper-mode contacts need candidate radius R >= activation r1");
    candidate_start_.assign(p.size() + 1, 0);
    for_pairs_within(p, settings_.candidate_radius, [&](std::uint32_t i, std::uint32_t j) {
      ++candidate_start_[i + 1];
      candidate_.push_back(j); // emitted in ascending (i, j) order
    });
    for (std::size_t i = 0; i < p.size(); ++i)
      candidate_start_[i + 1] += candidate_start_[i];
  }
  build_pairs(p, slots);
}

bool Contacts::is_candidate(std::uint32_t i, std::uint32_t j) const {
  const auto b = candidate_.begin() + candidate_start_[i],
             e = candidate_.begin() + candidate_start_[i + 1];
  return std::binary_search(b, e, j);
}

void Contacts::build_pairs(const Particles& p, const BondSlots& slots) {
  pair_i_.clear();
  pair_j_.clear();
  pair_slot_.clear();
  const bool paper = settings_.mode == ContactMode::Paper;
  for_pairs_within(p, settings_.law.activation + settings_.skin,
                   [&](std::uint32_t i, std::uint32_t j) {
                     if (paper && !is_candidate(i, j))
                       return;
                     std::uint32_t slot = kNoSlot;
                     for (int k = 0; k < slots.stride; ++k)
                       if (slots.neighbour[slots.slot(i, k)] == j)
                         slot = std::uint32_t(slots.slot(i, k));
                     pair_i_.push_back(i);
                     pair_j_.push_back(j);
                     pair_slot_.push_back(slot);
                   });
  for (int d = 0; d < p.dim; ++d)
    reference_[d] = p.x[d];
  ++rebuilds_;
}

bool Contacts::needs_rebuild(const Particles& p) const {
  const double half_skin2 = 0.25 * settings_.skin * settings_.skin;
  const std::size_t n = p.size();
  int moved = 0;
#pragma omp parallel for reduction(| : moved) schedule(static) if (n >= kMinParallelItems)
  for (std::size_t i = 0; i < n; ++i) {
    double d2 = 0;
    for (int d = 0; d < p.dim; ++d) {
      const double e = p.x[d][i] - reference_[d][i];
      d2 += e * e;
    }
    moved |= d2 > half_skin2;
  }
  return moved != 0;
}

void Contacts::add_forces(Particles& p, const BondSlots& slots) {
  active_ = 0;
  if (settings_.mode == ContactMode::Off)
    return;
  if (needs_rebuild(p))
    build_pairs(p, slots);
  const double ra2 = settings_.law.activation * settings_.law.activation;
  const std::size_t np = pair_i_.size();
  const int D = p.dim;
  // Detect active pairs in parallel (flag per pair), apply them serially in list order.
  std::vector<std::uint8_t> active(np, 0);
#pragma omp parallel for schedule(static) if (np >= kMinParallelItems)
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = pair_i_[k], j = pair_j_[k];
    double r2 = 0;
    for (int d = 0; d < D; ++d) {
      const double e = p.x[d][i] - p.x[d][j];
      r2 += e * e;
    }
    active[k] = r2 < ra2 && (pair_slot_[k] == kNoSlot || slots.bond_class[pair_slot_[k]] == 0);
  }
  for (std::size_t k = 0; k < np; ++k) {
    if (!active[k])
      continue;
    const std::uint32_t i = pair_i_[k], j = pair_j_[k];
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
  double u = 0.0;
  for (std::size_t k = 0; k < pair_i_.size(); ++k) {
    if (pair_slot_[k] != kNoSlot && slots.bond_class[pair_slot_[k]] != 0)
      continue;
    double r2 = 0;
    for (int d = 0; d < p.dim; ++d) {
      const double e = p.x[d][pair_i_[k]] - p.x[d][pair_j_[k]];
      r2 += e * e;
    }
    u += settings_.law.potential(std::sqrt(r2));
  }
  return u;
}

ContactsState Contacts::save() const {
  ContactsState s;
  s.candidate_start = candidate_start_;
  s.candidate = candidate_;
  s.pair_i = pair_i_;
  s.pair_j = pair_j_;
  s.pair_slot = pair_slot_;
  for (int d = 0; d < 3; ++d)
    s.reference[d] = reference_[d];
  s.active = active_;
  s.rebuilds = rebuilds_;
  return s;
}

void Contacts::restore(const ContactsState& s) {
  candidate_start_ = s.candidate_start;
  candidate_ = s.candidate;
  pair_i_ = s.pair_i;
  pair_j_ = s.pair_j;
  pair_slot_ = s.pair_slot;
  for (int d = 0; d < 3; ++d)
    reference_[d] = s.reference[d];
  active_ = std::size_t(s.active);
  rebuilds_ = std::size_t(s.rebuilds);
}

} // namespace pm
