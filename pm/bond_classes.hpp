// Bond classes: one per (bond type, neighbour shell). A class fixes the law, the rest length
// and the break length; the kernel reads them as small parallel arrays indexed by class id.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "force_law.hpp"

namespace pm {

struct BondClass {
  std::string type_name;   // the material's bond type (phase pair)
  int shell = 0;           // 0: nearest neighbours, 1: next-nearest (BCC)
  PowerLaw law;            // H chosen so that F(rest_length) = 0
  double rest_length = 0;  // [m]
  double break_length = 0; // [m]; the bond breaks once r > break_length
};

// Class 0 is reserved for "no bond": G = H = 0 and an infinite break length.
struct BondClassTable {
  std::vector<BondClass> classes{BondClass{"none", 0, PowerLaw{2, 3, 0.0, 0.0}, 1.0, 1e300}};
  // Kernel views (filled by finalize()).
  std::vector<double> G, H, break2, u_rest;
  std::vector<int> p, q;
  // Per class, as 64-bit lanes for the AVX-512 kernel's permutes and gathers: the exponent
  // group (force_law.hpp: index into kCompiledExponents, or kRuntimeGroup), 1 << group (0 for
  // class 0, so an OR over a segment's classes tells which laws it holds), p + 1 and q + 1.
  std::vector<std::int64_t> group, group_bit, p1, q1;

  int add(const BondClass& c) {
    classes.push_back(c);
    return int(classes.size()) - 1;
  }
  std::size_t size() const { return classes.size(); }

  // True if every real class uses the same (p, q), so a fixed-exponent kernel applies.
  bool uniform_exponents(int& p_out, int& q_out) const {
    if (classes.size() < 2)
      return false;
    p_out = classes[1].law.p;
    q_out = classes[1].law.q;
    for (std::size_t c = 2; c < classes.size(); ++c)
      if (classes[c].law.p != p_out || classes[c].law.q != q_out)
        return false;
    return true;
  }

  // OR of 1 << group over the real classes: which exponent groups the table uses (after
  // finalize()).
  std::int64_t groups_used() const {
    std::int64_t bits = 0;
    for (std::size_t c = 1; c < group_bit.size(); ++c)
      bits |= group_bit[c];
    return bits;
  }

  void finalize() {
    const std::size_t n = classes.size();
    G.resize(n);
    H.resize(n);
    break2.resize(n);
    u_rest.resize(n);
    p.resize(n);
    q.resize(n);
    group.resize(n);
    group_bit.resize(n);
    p1.resize(n);
    q1.resize(n);
    for (std::size_t c = 0; c < n; ++c) {
      const BondClass& b = classes[c];
      G[c] = b.law.G;
      H[c] = b.law.H;
      p[c] = b.law.p;
      q[c] = b.law.q;
      group[c] = c == 0 ? 0 : exponent_group(b.law.p, b.law.q);
      group_bit[c] = c == 0 ? 0 : std::int64_t(1) << group[c];
      p1[c] = b.law.p + 1;
      q1[c] = b.law.q + 1;
      break2[c] = b.break_length >= 1e150 ? 1e300 : b.break_length * b.break_length;
      u_rest[c] = c == 0 ? 0.0 : b.law.potential(b.rest_length);
    }
  }
};

} // namespace pm
