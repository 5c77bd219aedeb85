#include "contact_pair_list.hpp"

#include "bond_forces.hpp" // kMinParallelItems

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace pm {
namespace {

// Cell keys: a particle's cell coordinates (cells of edge h) packed into one 64-bit key,
// x in the low bits, kCellBits per axis. Particles sorted by key put the cells of a
// neighbour row (dx = -1..1 at fixed dy, dz) at consecutive keys, found by one binary
// search; the cells exist only where particles are, so debris flying far apart neither grows
// a dense grid nor coarsens it. Coordinates beyond the 2^kCellBits cells are clamped into
// the edge cells, which only makes those cells fuller: the distance test decides.
constexpr int kCellBits = 20;
constexpr std::int64_t kCellMax = (std::int64_t(1) << kCellBits) - 3; // room for the +-1

// Cell coordinate of x along one axis, offset by 1 so that c - 1 >= 0. Computed in double
// and clamped before the cast: a state that blew up (inf, NaN or 1e300 positions, before the
// run's guard stops it, or read from a damaged checkpoint) must not overflow the conversion
// (UB; found by fuzz_checkpoint). NaN lands in cell 1.
inline std::int64_t cell_coordinate(double x, double origin, double h) {
  const double c = std::floor((x - origin) / h);
  return 1 + (c > 0 ? std::int64_t(std::min(c, double(kCellMax))) : std::int64_t(0));
}

inline std::uint64_t pack_cell(std::int64_t cx, std::int64_t cy, std::int64_t cz) {
  return std::uint64_t(cx) | std::uint64_t(cy) << kCellBits | std::uint64_t(cz) << (2 * kCellBits);
}

inline std::uint64_t pack_pair(std::uint32_t i, std::uint32_t j) {
  return std::uint64_t(i) << 32 | j;
}

// Calls emit(i, j) for every pair i < j closer than cutoff, in ascending (i, j) order (the
// paper-mode candidates at t = 0; one pass, so a plain cell list from the lowest particle).
template <class Emit> void for_pairs_within(const Particles& p, double cutoff, Emit&& emit) {
  const std::size_t n = p.size();
  if (n == 0)
    return;
  const int D = p.dim;
  std::array<double, 3> lo{0, 0, 0};
  for (int d = 0; d < D; ++d)
    lo[std::size_t(d)] = *std::min_element(p.x[d].begin(), p.x[d].end());
  std::vector<std::array<std::int64_t, 3>> cell(n);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> sorted(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d)
      cell[i][std::size_t(d)] = d < D ? cell_coordinate(p.x[d][i], lo[std::size_t(d)], cutoff) : 1;
    sorted[i] = {pack_cell(cell[i][0], cell[i][1], cell[i][2]), std::uint32_t(i)};
  }
  std::sort(sorted.begin(), sorted.end());
  const double cut2 = cutoff * cutoff;
  std::vector<std::uint32_t> found;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& c = cell[i];
    found.clear();
    for (std::int64_t dz = (D > 2 ? -1 : 0); dz <= (D > 2 ? 1 : 0); ++dz)
      for (std::int64_t dy = (D > 1 ? -1 : 0); dy <= (D > 1 ? 1 : 0); ++dy) {
        const std::uint64_t first = pack_cell(c[0] - 1, c[1] + dy, c[2] + dz);
        const std::uint64_t last = pack_cell(c[0] + 1, c[1] + dy, c[2] + dz);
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

// Runs body(k, out) for k = 0 .. count - 1, each appending to `out`, and returns the
// concatenation in k order whatever the thread count: each thread takes one contiguous
// range of k and its own buffer; the buffers are joined in thread order.
template <class Body>
void ordered_collect(std::size_t count, std::vector<std::uint64_t>& out, Body&& body) {
  out.clear();
  const bool parallel = count >= kMinParallelItems / 16 && omp_get_max_threads() > 1;
  if (!parallel) {
    for (std::size_t k = 0; k < count; ++k)
      body(k, out);
    return;
  }
  std::vector<std::vector<std::uint64_t>> part(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
  {
    const std::size_t t = std::size_t(omp_get_thread_num()),
                      nt = std::size_t(omp_get_num_threads());
    const std::size_t k0 = count * t / nt, k1 = count * (t + 1) / nt;
    for (std::size_t k = k0; k < k1; ++k)
      body(k, part[t]);
  }
  std::size_t total = 0;
  for (const auto& v : part)
    total += v.size();
  out.reserve(total);
  for (const auto& v : part)
    out.insert(out.end(), v.begin(), v.end());
}

} // namespace

ContactPairList::ContactPairList(double cutoff, double skin, double candidate_radius,
                                 const Particles& p, const BondSlots& slots,
                                 double max_mover_fraction)
    : cutoff_(cutoff), skin_(skin), max_mover_fraction_(max_mover_fraction),
      paper_(candidate_radius > 0) {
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

std::uint64_t ContactPairList::cell_key(std::uint32_t i) const {
  std::int64_t c[3] = {1, 1, 1};
  for (int d = 0; d < 3; ++d)
    if (!reference_[d].empty())
      c[d] = cell_coordinate(reference_[d][i], cell_origin_[std::size_t(d)], 2 * cutoff_);
  return pack_cell(c[0], c[1], c[2]);
}

constexpr std::uint64_t kEmptyCell = ~std::uint64_t(0); // never a key: keys use 60 bits
constexpr std::uint32_t kEndOfChain = ~0u;

// Table slot of `key`, or of the empty slot where it would go (linear probing).
inline std::size_t ContactPairList::find_cell(std::uint64_t key) const {
  const std::size_t mask = table_.size() - 1;
  // Fibonacci hashing of the row (cy, cz), plus cx: the three cells of a row (dx = -1..1)
  // probe from adjacent slots, i.e. mostly one cache line.
  const std::uint64_t row = key >> kCellBits, cx = key & ((std::uint64_t(1) << kCellBits) - 1);
  std::size_t h = std::size_t(((row * 0x9E3779B97F4A7C15ull) >> 32) + cx) & mask;
  while (table_[h].key != key && table_[h].key != kEmptyCell)
    h = (h + 1) & mask;
  return h;
}

void ContactPairList::file_particle(std::uint32_t i) {
  const std::uint64_t key = cell_key(i);
  const std::size_t h = find_cell(key);
  if (table_[h].key == kEmptyCell) {
    table_[h] = {key, kEndOfChain};
    ++table_used_;
  }
  chain_next_[i] = table_[h].head;
  table_[h].head = i;
  particle_cell_[i] = key;
}

// Takes i out of its cell's chain (chains are a few particles long: cells of edge r_a + skin).
// An emptied cell keeps its table slot until the next build_table.
void ContactPairList::unfile_particle(std::uint32_t i) {
  const std::size_t h = find_cell(particle_cell_[i]);
  std::uint32_t* link = &table_[h].head;
  while (*link != i)
    link = &chain_next_[*link];
  *link = chain_next_[i];
}

// The table built afresh from the references, sized for twice the particles (load <= 1/2
// until as many cells again have been entered by movers).
void ContactPairList::build_table(std::size_t n) {
  std::size_t size = 16;
  while (size < 4 * n)
    size *= 2;
  table_.assign(size, Cell{kEmptyCell, kEndOfChain});
  table_used_ = 0;
  chain_next_.assign(n, kEndOfChain);
  particle_cell_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    file_particle(std::uint32_t(i));
  cells_current_ = true;
}

// Calls f(j) for every particle j != i whose reference is within the cutoff c of i's.
// Cells have edge 2c, so along each axis the interval [x - c, x + c] lies in two cells: the
// particle's own and the one on the side of the nearer face (2^dim cells searched, not 3^dim).
// Clamped coordinates (far outside the grid) search both neighbours.
template <class F> void ContactPairList::search(std::uint32_t i, int D, F&& f) const {
  const double edge = 2 * cutoff_;
  std::int64_t first[3] = {1, 1, 1}, last[3] = {1, 1, 1};
  for (int d = 0; d < D; ++d) {
    const double o = cell_origin_[std::size_t(d)], x = reference_[d][i];
    const std::int64_t c = cell_coordinate(x, o, edge);
    const double u = (x - o) / edge, fl = std::floor(u);
    if (fl > 0 && fl < double(kCellMax)) {
      first[d] = u - fl < 0.5 ? c - 1 : c;
      last[d] = first[d] + 1;
    } else {
      first[d] = c - 1;
      last[d] = c + 1;
    }
  }
  const double cut2 = cutoff_ * cutoff_;
  const double xi[3] = {reference_[0][i], D > 1 ? reference_[1][i] : 0.0,
                        D > 2 ? reference_[2][i] : 0.0};
  const std::uint32_t* next = chain_next_.data();
  for (std::int64_t cz = first[2]; cz <= last[2]; ++cz)
    for (std::int64_t cy = first[1]; cy <= last[1]; ++cy)
      for (std::int64_t cx = first[0]; cx <= last[0]; ++cx) {
        const std::size_t h = find_cell(pack_cell(cx, cy, cz));
        for (std::uint32_t j = table_[h].head; j != kEndOfChain; j = next[j]) {
          if (j == i)
            continue;
          double r2 = 0;
          for (int d = 0; d < D; ++d) {
            const double e = xi[d] - reference_[d][j];
            r2 += e * e;
          }
          if (r2 <= cut2)
            f(j);
        }
      }
}

// Pair arrays from packed, sorted (i, j), with the slot of each pair's bond in i's row.
void ContactPairList::emit_pairs(const std::vector<std::uint64_t>& packed, const BondSlots& slots,
                                 std::vector<std::uint32_t>& pi, std::vector<std::uint32_t>& pj,
                                 std::vector<std::uint32_t>& ps) const {
  const std::size_t m = packed.size();
  pi.resize(m);
  pj.resize(m);
  ps.resize(m);
#pragma omp parallel for schedule(static) if (m >= kMinParallelItems)
  for (std::size_t q = 0; q < m; ++q) {
    const std::uint32_t i = std::uint32_t(packed[q] >> 32), j = std::uint32_t(packed[q]);
    std::uint32_t slot = kNoBondSlot;
    for (int k = 0; k < slots.stride; ++k)
      if (slots.neighbour[slots.slot(i, k)] == j)
        slot = std::uint32_t(slots.slot(i, k));
    pi[q] = i;
    pj[q] = j;
    ps[q] = slot;
  }
}

// Every reference reset to the particle's position, the cell table built anew from an origin
// 2^18 cells below the lowest particle (room for debris on either side before any clamping),
// and every particle searched for its partners j > i.
void ContactPairList::build(const Particles& p, const BondSlots& slots) {
  const int D = p.dim;
  const std::size_t n = p.size();
  cell_origin_.assign(3, 0.0);
  for (int d = 0; d < 3; ++d)
    reference_[d].clear();
  for (int d = 0; d < D; ++d) {
    reference_[d] = p.x[d];
    const double lo = n ? *std::min_element(p.x[d].begin(), p.x[d].end()) : 0.0;
    cell_origin_[std::size_t(d)] = lo - double(std::int64_t(1) << 18) * 2 * cutoff_;
  }
  build_table(n);
  std::vector<std::uint64_t> packed;
  ordered_collect(n, packed, [&](std::size_t k, std::vector<std::uint64_t>& out) {
    const std::uint32_t i = std::uint32_t(k);
    const std::size_t first = out.size();
    search(i, D, [&](std::uint32_t j) {
      if (j > i && allowed(i, j))
        out.push_back(pack_pair(i, j));
    });
    std::sort(out.begin() + std::ptrdiff_t(first), out.end());
  });
  emit_pairs(packed, slots, pair_i_, pair_j_, pair_slot_);
  ++rebuilds_;
  ++full_rebuilds_;
}

namespace {
// mover[i] = |x_i - ref_i|^2 > half_skin2; returns how many. D fixed at compile time and
// plain pointers, so the loop vectorises (it runs every step over every particle).
template <int D>
std::size_t mark_movers(const Particles& p, const std::vector<double> (&ref)[3], double half_skin2,
                        std::uint8_t* mover) {
  const std::size_t n = p.size();
  // One pointer per axis (not an array of them: GCC would gather through it).
  const double *x0 = p.x[0].data(), *x1 = p.x[1].data(), *x2 = D > 2 ? p.x[2].data() : nullptr;
  const double *r0 = ref[0].data(), *r1 = ref[1].data(), *r2 = D > 2 ? ref[2].data() : nullptr;
  std::size_t count = 0;
#pragma omp parallel for simd reduction(+ : count) schedule(static) if (n >= kMinParallelItems)
  for (std::size_t i = 0; i < n; ++i) {
    const double e0 = x0[i] - r0[i], e1 = x1[i] - r1[i];
    double d2 = e0 * e0 + e1 * e1;
    if constexpr (D > 2) {
      const double e2 = x2[i] - r2[i];
      d2 += e2 * e2;
    }
    const bool m = d2 > half_skin2;
    mover[i] = std::uint8_t(m);
    count += std::size_t(m);
  }
  return count;
}
} // namespace

// Marks the particles farther than skin / 2 from their reference; returns how many.
std::size_t ContactPairList::find_movers(const Particles& p) {
  const double half_skin2 = 0.25 * skin_ * skin_;
  is_mover_.resize(p.size());
  return p.dim == 2 ? mark_movers<2>(p, reference_, half_skin2, is_mover_.data())
                    : mark_movers<3>(p, reference_, half_skin2, is_mover_.data());
}

// The movers get new references and are searched against everyone; pairs with a mover are
// replaced by what that search finds, the others kept. Both lists are sorted, so the result
// is their merge. Cost: one O(n) pass over the mover flags, O(listed pairs) for the merge, and
// one search (2^dim table look-ups) per mover.
void ContactPairList::partial_update(const Particles& p, const BondSlots& slots) {
  const int D = p.dim;
  const std::size_t n = p.size();
  const std::uint8_t* mover = is_mover_.data();
  mover_list_.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (mover[i])
      mover_list_.push_back(std::uint32_t(i));
  const std::size_t m = mover_list_.size();
  // New references, and the movers refiled in the cell table (built afresh if the cells
  // entered since its build could take it past half full).
  if (2 * (table_used_ + m) > table_.size()) {
    for (std::size_t q = 0; q < m; ++q)
      for (int d = 0; d < D; ++d)
        reference_[d][mover_list_[q]] = p.x[d][mover_list_[q]];
    build_table(n);
  } else {
    for (std::size_t q = 0; q < m; ++q) {
      const std::uint32_t i = mover_list_[q];
      unfile_particle(i);
      for (int d = 0; d < D; ++d)
        reference_[d][i] = p.x[d][i];
      file_particle(i);
    }
  }
  // Pairs found from the movers; a pair of two movers is taken from its lower end only.
  std::vector<std::uint64_t> found;
  ordered_collect(m, found, [&](std::size_t q, std::vector<std::uint64_t>& out) {
    const std::uint32_t i = mover_list_[q];
    search(i, D, [&](std::uint32_t j) {
      if (mover[j] && j < i)
        return;
      const std::uint32_t a = std::min(i, j), b = std::max(i, j);
      if (allowed(a, b))
        out.push_back(pack_pair(a, b));
    });
  });
  std::sort(found.begin(), found.end());
  std::vector<std::uint32_t> fi, fj, fs;
  emit_pairs(found, slots, fi, fj, fs);
  // Merge the kept pairs (neither end moved) with the found ones; both sorted, disjoint.
  const std::size_t np = pair_i_.size(), nf = found.size();
  std::vector<std::uint32_t> ni, nj, ns;
  ni.reserve(np + nf);
  nj.reserve(np + nf);
  ns.reserve(np + nf);
  std::size_t a = 0, b = 0;
  while (a < np || b < nf) {
    if (a < np && (mover[pair_i_[a]] || mover[pair_j_[a]])) {
      ++a;
      continue;
    }
    if (b == nf || (a < np && pack_pair(pair_i_[a], pair_j_[a]) < found[b])) {
      ni.push_back(pair_i_[a]);
      nj.push_back(pair_j_[a]);
      ns.push_back(pair_slot_[a++]);
    } else {
      ni.push_back(fi[b]);
      nj.push_back(fj[b]);
      ns.push_back(fs[b++]);
    }
  }
  pair_i_.swap(ni);
  pair_j_.swap(nj);
  pair_slot_.swap(ns);
  ++rebuilds_;
  movers_ += m;
}

bool ContactPairList::update(const Particles& p, const BondSlots& slots) {
  for (int d = 0; d < p.dim; ++d)
    if (reference_[d].size() != p.size())
      throw std::invalid_argument("contact pair list: " + std::to_string(reference_[d].size()) +
                                  " reference positions for " + std::to_string(p.size()) +
                                  " particles");
  const std::size_t movers = find_movers(p);
  if (movers == 0)
    return false;
  // No cell list to update in place: a checkpoint from before the partial updates.
  if (cell_origin_.size() != 3 || double(movers) > max_mover_fraction_ * double(p.size())) {
    build(p, slots);
    return true;
  }
  if (!cells_current_)
    build_table(p.size()); // after a restore: derived from the references
  partial_update(p, slots);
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
  s.cell_origin = cell_origin_;
  s.rebuilds = rebuilds_;
  s.full_rebuilds = full_rebuilds_;
  s.movers = movers_;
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
  cell_origin_ = s.cell_origin;
  rebuilds_ = std::size_t(s.rebuilds);
  full_rebuilds_ = std::size_t(s.full_rebuilds);
  movers_ = std::size_t(s.movers);
  cells_current_ = false; // the cell table is built again from the references when needed
}

} // namespace pm
