#include "bond_forces.hpp"

#include <cmath>

namespace pm {
namespace {

template <int D, class Exponents>
void kernel(const BondSlots& slots, const BondClassTable& t, Particles& p,
            std::vector<std::uint8_t>& over_break) {
  const std::size_t n = p.size();
  const int S = slots.stride;
  const std::size_t nblocks = (n + kBlock - 1) / kBlock;
  over_break.assign(nblocks, 0);
  const std::uint32_t* nbr = slots.neighbour.data();
  const std::uint8_t* cls = slots.bond_class.data();
  const double* G = t.G.data();
  const double* H = t.H.data();
  const int* pe = t.p.data();
  const int* qe = t.q.data();
  const double* b2 = t.break2.data();
  const double* x0 = p.x[0].data();
  const double* x1 = p.x[1].data();
  const double* x2 = D == 3 ? p.x[2].data() : nullptr;
  double* f0 = p.f[0].data();
  double* f1 = p.f[1].data();
  double* f2 = D == 3 ? p.f[2].data() : nullptr;

#pragma omp parallel for schedule(static)
  for (std::size_t blk = 0; blk < nblocks; ++blk) {
    const std::size_t i0 = blk * kBlock;
    const std::size_t m = std::min(kBlock, n - i0);
    alignas(64) double a0[kBlock] = {}, a1[kBlock] = {}, a2[kBlock] = {};
    int over = 0;
    for (int k = 0; k < S; ++k) {
#pragma omp simd reduction(| : over)
      for (std::size_t l = 0; l < m; ++l) {
        const std::size_t i = i0 + l;
        const std::size_t s = i * S + k;
        const std::uint32_t j = nbr[s];
        const int c = cls[s];
        const double dx = x0[i] - x0[j];
        const double dy = x1[i] - x1[j];
        const double dz = D == 3 ? x2[i] - x2[j] : 0.0;
        double r2 = dx * dx + dy * dy + dz * dz;
        r2 = c == 0 ? 1.0 : r2; // empty slot points at i itself; G = H = 0 there
        const double inv_r = 1.0 / std::sqrt(r2);
        const double fr = Exponents::force_over_r(inv_r, G[c], H[c], pe[c], qe[c]);
        a0[l] += fr * dx;
        a1[l] += fr * dy;
        if constexpr (D == 3) a2[l] += fr * dz;
        over |= r2 > b2[c];
      }
    }
    for (std::size_t l = 0; l < m; ++l) {
      f0[i0 + l] = a0[l];
      f1[i0 + l] = a1[l];
      if constexpr (D == 3) f2[i0 + l] = a2[l];
    }
    over_break[blk] = std::uint8_t(over);
  }
}

// The (p, q) pairs with a compile-time kernel: the paper's, LJ 12-6 and its 2-D cousin.
template <int D, class Fn> void dispatch(const BondClassTable& t, Fn&& fn) {
  int p = 0, q = 0;
  if (t.uniform_exponents(p, q)) {
    if (p == 7 && q == 14) return fn(FixedExponents<7, 14>{});
    if (p == 3 && q == 5) return fn(FixedExponents<3, 5>{});
    if (p == 5 && q == 10) return fn(FixedExponents<5, 10>{});
    if (p == 2 && q == 10) return fn(FixedExponents<2, 10>{});
    if (p == 7 && q == 13) return fn(FixedExponents<7, 13>{});
  }
  return fn(RuntimeExponents{});
}

} // namespace

void compute_bond_forces(const BondSlots& slots, const BondClassTable& classes, Particles& p,
                         std::vector<std::uint8_t>& over_break) {
  if (p.dim == 2)
    dispatch<2>(classes, [&](auto e) { kernel<2, decltype(e)>(slots, classes, p, over_break); });
  else
    dispatch<3>(classes, [&](auto e) { kernel<3, decltype(e)>(slots, classes, p, over_break); });
}

const char* bond_kernel_name(const BondClassTable& classes) {
  const char* name = "runtime";
  dispatch<2>(classes, [&](auto e) {
    if constexpr (decltype(e)::fixed) name = "fixed";
  });
  return name;
}

double bond_energy(const BondSlots& slots, const BondClassTable& t, const Particles& p) {
  const std::size_t n = p.size();
  const int S = slots.stride;
  const std::size_t nblocks = (n + kBlock - 1) / kBlock;
  std::vector<double> partial(nblocks, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t blk = 0; blk < nblocks; ++blk) {
    double e = 0.0;
    for (std::size_t i = blk * kBlock; i < std::min(n, (blk + 1) * kBlock); ++i)
      for (int k = 0; k < S; ++k) {
        const std::size_t s = slots.slot(i, k);
        const std::uint32_t j = slots.neighbour[s];
        const int c = slots.bond_class[s];
        if (c == 0 || j < i) continue; // each bond once
        double r2 = 0.0;
        for (int d = 0; d < p.dim; ++d) {
          const double dx = p.x[d][i] - p.x[d][j];
          r2 += dx * dx;
        }
        const double inv_r = 1.0 / std::sqrt(r2);
        e += RuntimeExponents::potential(inv_r, t.G[c], t.H[c], t.p[c], t.q[c]) - t.u_rest[c];
      }
    partial[blk] = e;
  }
  double total = 0.0;
  for (double e : partial) total += e; // fixed order
  return total;
}

} // namespace pm
