#include "fragments.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <boost/pending/disjoint_sets.hpp>

namespace pm {
namespace {

struct Csr {
  std::vector<std::size_t> start; // n + 1
  std::vector<std::uint32_t> to, bond;
};

Csr adjacency(std::size_t n, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& bonds) {
  Csr g;
  g.start.assign(n + 1, 0);
  for (const auto& [i, j] : bonds) {
    if (i >= n || j >= n || i == j)
      throw std::invalid_argument("fragments: bond (" + std::to_string(i) + ", " +
                                  std::to_string(j) + ") is not between two of the " +
                                  std::to_string(n) + " particles");
    ++g.start[i + 1];
    ++g.start[j + 1];
  }
  for (std::size_t i = 0; i < n; ++i)
    g.start[i + 1] += g.start[i];
  g.to.resize(g.start[n]);
  g.bond.resize(g.start[n]);
  std::vector<std::size_t> fill(g.start.begin(), g.start.end() - 1);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    const auto [i, j] = bonds[b];
    g.to[fill[i]] = j;
    g.bond[fill[i]++] = std::uint32_t(b);
    g.to[fill[j]] = i;
    g.bond[fill[j]++] = std::uint32_t(b);
  }
  return g;
}

// Least-squares line y = a + b x; returns (a, b, r^2).
std::array<double, 3> fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = double(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
    syy += y[k] * y[k];
  }
  const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n, cxy = sxy - sx * sy / n;
  const double b = cxy / vx, a = (sy - b * sx) / n;
  return {a, b, vy > 0 ? cxy * cxy / (vx * vy) : 1.0};
}

double size_of(int dim, double measure) {
  return dim == 2 ? 2.0 * std::sqrt(measure / std::numbers::pi)
                  : std::cbrt(6.0 * measure / std::numbers::pi);
}

// The size passed by `fraction` of the mass: the smallest fragment size at which the
// cumulative passing fraction reaches it (the passing curve of discrete pieces is a step
// function; interpolating between pieces would invent sizes no fragment has).
double passing_size(const std::vector<std::pair<double, double>>& passing, double fraction) {
  for (const auto& [d, p] : passing)
    if (p >= fraction * (1 - 1e-12))
      return d;
  return passing.empty() ? 0.0 : passing.back().first;
}

} // namespace

std::vector<std::uint8_t>
bridge_bonds(std::size_t n, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& bonds) {
  const Csr g = adjacency(n, bonds);
  std::vector<std::uint8_t> bridge(bonds.size(), 0);
  constexpr std::uint32_t unseen = 0xFFFFFFFFu;
  std::vector<std::uint32_t> order(n, unseen), low(n, 0);
  // Explicit DFS stack: (vertex, bond it was entered by, next adjacency position).
  struct Frame {
    std::uint32_t v, via;
    std::size_t next;
  };
  std::vector<Frame> stack;
  std::uint32_t counter = 0;
  for (std::uint32_t root = 0; root < n; ++root) {
    if (order[root] != unseen)
      continue;
    order[root] = low[root] = counter++;
    stack.push_back({root, unseen, g.start[root]});
    while (!stack.empty()) {
      Frame& f = stack.back();
      if (f.next < g.start[f.v + 1]) {
        const std::size_t e = f.next++;
        if (g.bond[e] == f.via)
          continue; // the bond we came in by
        const std::uint32_t w = g.to[e];
        if (order[w] == unseen) {
          order[w] = low[w] = counter++;
          stack.push_back({w, g.bond[e], g.start[w]});
        } else {
          low[f.v] = std::min(low[f.v], order[w]);
        }
      } else {
        const Frame done = f;
        stack.pop_back();
        if (!stack.empty()) {
          const std::uint32_t parent = stack.back().v;
          low[parent] = std::min(low[parent], low[done.v]);
          if (low[done.v] > order[parent])
            bridge[done.via] = 1;
        }
      }
    }
  }
  return bridge;
}

FragmentAnalysis analyse_fragments(const FragmentInput& in, const FragmentOptions& options) {
  const std::size_t n = in.mass.size();
  if (!(in.dim == 2 || in.dim == 3) || !(in.site_measure > 0))
    throw std::invalid_argument("fragments: need dim 2 or 3 and a positive site measure");
  // Components of the bond graph (less its bridges under the two-edge rule).
  std::vector<std::uint8_t> cut;
  if (options.rule == FragmentRule::TwoEdgeConnected)
    cut = bridge_bonds(n, in.bonds);
  std::vector<std::size_t> rank(n), parent(n);
  boost::disjoint_sets<std::size_t*, std::size_t*> sets(rank.data(), parent.data());
  for (std::size_t i = 0; i < n; ++i)
    sets.make_set(i);
  for (std::size_t b = 0; b < in.bonds.size(); ++b)
    if (cut.empty() || !cut[b])
      sets.union_set(in.bonds[b].first, in.bonds[b].second);

  // One fragment per root, summed in particle order (deterministic).
  std::vector<std::int64_t> id_of_root(n, -1);
  std::vector<Fragment> frags;
  std::vector<std::uint32_t> raw_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = sets.find_set(i);
    if (id_of_root[r] < 0) {
      id_of_root[r] = std::int64_t(frags.size());
      frags.emplace_back();
    }
    Fragment& f = frags[std::size_t(id_of_root[r])];
    raw_of[i] = std::uint32_t(id_of_root[r]);
    f.particles += 1;
    f.mass += in.mass[i];
    for (int d = 0; d < in.dim; ++d) {
      f.centre[d] += in.mass[i] * in.x[d][i];
      f.velocity[d] += in.mass[i] * (in.v[d] ? in.v[d][i] : 0.0);
    }
  }
  FragmentAnalysis out;
  for (Fragment& f : frags) {
    for (int d = 0; d < in.dim; ++d) {
      f.centre[d] /= f.mass;
      f.velocity[d] /= f.mass;
    }
    f.size = size_of(in.dim, double(f.particles) * in.site_measure);
    f.debris = f.particles < options.debris_below;
    out.total_mass += f.mass;
  }
  // Largest first (ties by first particle, i.e. creation order: stable sort).
  std::vector<std::uint32_t> by_mass(frags.size());
  for (std::uint32_t k = 0; k < by_mass.size(); ++k)
    by_mass[k] = k;
  std::stable_sort(by_mass.begin(), by_mass.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return frags[a].mass > frags[b].mass; });
  std::vector<std::uint32_t> rank_of(frags.size());
  for (std::uint32_t k = 0; k < by_mass.size(); ++k) {
    rank_of[by_mass[k]] = k;
    out.fragments.push_back(frags[by_mass[k]]);
  }
  out.fragment_of.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    out.fragment_of[i] = rank_of[raw_of[i]];

  out.original_size = size_of(in.dim, double(n) * in.site_measure);
  double debris_mass = 0;
  for (const Fragment& f : out.fragments) {
    if (f.debris) {
      ++out.debris_count;
      debris_mass += f.mass;
    } else {
      ++out.count;
    }
  }
  if (n == 0)
    return out;
  out.debris_mass_fraction = debris_mass / out.total_mass;
  out.largest_mass_fraction = out.fragments.front().mass / out.total_mass;

  // Passing curve over all mass (debris included: it passes the finest sieve).
  std::vector<const Fragment*> by_size;
  for (const Fragment& f : out.fragments)
    by_size.push_back(&f);
  std::stable_sort(by_size.begin(), by_size.end(),
                   [](const Fragment* a, const Fragment* b) { return a->size < b->size; });
  double cumulative = 0;
  for (const Fragment* f : by_size) {
    cumulative += f->mass;
    const double fraction = std::min(1.0, cumulative / out.total_mass);
    if (!out.passing.empty() && out.passing.back().first == f->size)
      out.passing.back().second = fraction;
    else
      out.passing.emplace_back(f->size, fraction);
  }
  out.p50 = passing_size(out.passing, 0.5);
  out.p80 = passing_size(out.passing, 0.8);
  double below = 0;
  for (const Fragment& f : out.fragments)
    if (f.size <= out.original_size / 10)
      below += f.mass;
  out.t10 = 100.0 * below / out.total_mass;

  // Fits on the points strictly inside (0, 1).
  std::vector<double> lx, rr, ggs;
  for (const auto& [d, p] : out.passing)
    if (p > 0 && p < 1) {
      lx.push_back(std::log(d));
      rr.push_back(std::log(-std::log(1 - p)));
      ggs.push_back(std::log(p));
    }
  // At least three points: two always fit exactly and say nothing about the distribution.
  if (lx.size() >= 3) {
    const auto [a1, b1, r1] = fit_line(lx, rr); // y = n ln d - n ln d63
    out.rosin_rammler = {std::exp(-a1 / b1), b1, r1, lx.size()};
    const auto [a2, b2, r2] = fit_line(lx, ggs); // ln P = m ln d - m ln dmax
    out.gates_gaudin_schuhmann = {std::exp(-a2 / b2), b2, r2, lx.size()};
  }
  return out;
}

} // namespace pm
