#include "contact_pair_list.hpp"

#include "bond_forces.hpp" // kMinParallelItems

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace pm {
namespace {

// Calls emit(i, j) for every pair i < j closer than cutoff, in ascending (i, j) order.
// Particles are binned into cubic cells of edge `cutoff` that exist only where particles
// are: each particle's cell coordinates are packed into one 64-bit key (x in the low bits,
// kCellBits per axis) and the particles sorted by key. The cells of a neighbour row
// (dx = -1..1 at fixed dy, dz) are then consecutive keys, found by one binary search. The
// cost is O(n log n) whatever the extent of the cloud: debris flying far apart neither grows
// a dense grid nor coarsens it (a coarse grid around a dense core makes the search
// quadratic). Coordinates beyond 2^kCellBits cells from the lowest particle are clamped into
// the last cell, which only makes that cell fuller: the distance test decides.
template <class Emit> void for_pairs_within(const Particles& p, double cutoff, Emit&& emit) {
  const std::size_t n = p.size();
  if (n == 0)
    return;
  constexpr int kCellBits = 20;
  constexpr std::int64_t kCellMax = (std::int64_t(1) << kCellBits) - 3; // room for the +-1
  const int D = p.dim;
  Vec3 lo{0, 0, 0};
  for (int d = 0; d < D; ++d)
    lo[d] = *std::min_element(p.x[d].begin(), p.x[d].end());
  // Cell coordinate of particle i along d, offset by 1 so that c - 1 >= 0. Computed in
  // double and clamped before the cast: a state that blew up (inf, NaN or 1e300 positions,
  // before the run's guard stops it, or read from a damaged checkpoint) must not overflow the
  // conversion (UB; found by fuzz_checkpoint). NaN lands in cell 1.
  auto cell_of = [&](std::size_t i, int d) -> std::int64_t {
    const double c = std::floor((p.x[d][i] - lo[d]) / cutoff);
    return 1 + (c > 0 ? std::int64_t(std::min(c, double(kCellMax))) : std::int64_t(0));
  };
  auto key_of = [](std::int64_t cx, std::int64_t cy, std::int64_t cz) {
    return std::uint64_t(cx) | std::uint64_t(cy) << kCellBits |
           std::uint64_t(cz) << (2 * kCellBits);
  };
  std::vector<std::array<std::int64_t, 3>> cell(n);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> sorted(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d)
      cell[i][std::size_t(d)] = d < D ? cell_of(i, d) : 1;
    sorted[i] = {key_of(cell[i][0], cell[i][1], cell[i][2]), std::uint32_t(i)};
  }
  std::sort(sorted.begin(), sorted.end());
  const double cut2 = cutoff * cutoff;
  std::vector<std::uint32_t> found;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = cell[i];
    found.clear();
    for (std::int64_t dz = (D > 2 ? -1 : 0); dz <= (D > 2 ? 1 : 0); ++dz)
      for (std::int64_t dy = (D > 1 ? -1 : 0); dy <= (D > 1 ? 1 : 0); ++dy) {
        // The row of cells (c0 - 1 .. c0 + 1, c1 + dy, c2 + dz): consecutive keys.
        const std::uint64_t first = key_of(c[0] - 1, c[1] + dy, c[2] + dz);
        const std::uint64_t last = key_of(c[0] + 1, c[1] + dy, c[2] + dz);
        auto it = std::lower_bound(sorted.begin(), sorted.end(),
                                   std::pair<std::uint64_t, std::uint32_t>{first, 0});
        for (; it != sorted.end() && it->first <= last; ++it) {
          const std::uint32_t j = it->second;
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

} // namespace

ContactPairList::ContactPairList(double cutoff, double skin, double candidate_radius,
                                 const Particles& p, const BondSlots& slots)
    : cutoff_(cutoff), skin_(skin), paper_(candidate_radius > 0) {
  if (paper_) {
    candidate_start_.assign(p.size() + 1, 0);
    for_pairs_within(p, candidate_radius, [&](std::uint32_t i, std::uint32_t j) {
      ++candidate_start_[i + 1];
      candidate_.push_back(j); // emitted in ascending (i, j) order
    });
    for (std::size_t i = 0; i < p.size(); ++i)
      candidate_start_[i + 1] += candidate_start_[i];
  }
  build(p, slots);
}

bool ContactPairList::is_candidate(std::uint32_t i, std::uint32_t j) const {
  const auto b = candidate_.begin() + candidate_start_[i],
             e = candidate_.begin() + candidate_start_[i + 1];
  return std::binary_search(b, e, j);
}

void ContactPairList::build(const Particles& p, const BondSlots& slots) {
  pair_i_.clear();
  pair_j_.clear();
  pair_slot_.clear();
  for_pairs_within(p, cutoff_, [&](std::uint32_t i, std::uint32_t j) {
    if (paper_ && !is_candidate(i, j))
      return;
    std::uint32_t slot = kNoBondSlot;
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

bool ContactPairList::needs_rebuild(const Particles& p) const {
  const double half_skin2 = 0.25 * skin_ * skin_;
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

bool ContactPairList::update(const Particles& p, const BondSlots& slots) {
  if (!needs_rebuild(p))
    return false;
  build(p, slots);
  return true;
}

ContactPairListState ContactPairList::save() const {
  ContactPairListState s;
  s.candidate_start = candidate_start_;
  s.candidate = candidate_;
  s.pair_i = pair_i_;
  s.pair_j = pair_j_;
  s.pair_slot = pair_slot_;
  for (int d = 0; d < 3; ++d)
    s.reference[d] = reference_[d];
  s.rebuilds = rebuilds_;
  return s;
}

void ContactPairList::restore(const ContactPairListState& s) {
  candidate_start_ = s.candidate_start;
  candidate_ = s.candidate;
  pair_i_ = s.pair_i;
  pair_j_ = s.pair_j;
  pair_slot_ = s.pair_slot;
  for (int d = 0; d < 3; ++d)
    reference_[d] = s.reference[d];
  rebuilds_ = std::size_t(s.rebuilds);
}

} // namespace pm
