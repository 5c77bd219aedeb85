// Bond classes: one per (bond type, neighbour shell). A class fixes the law, the rest length
// and the break length; the kernel reads them as small parallel arrays indexed by class id.
#pragma once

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

  void finalize() {
    const std::size_t n = classes.size();
    G.resize(n);
    H.resize(n);
    break2.resize(n);
    u_rest.resize(n);
    p.resize(n);
    q.resize(n);
    for (std::size_t c = 0; c < n; ++c) {
      const BondClass& b = classes[c];
      G[c] = b.law.G;
      H[c] = b.law.H;
      p[c] = b.law.p;
      q[c] = b.law.q;
      break2[c] = b.break_length >= 1e150 ? 1e300 : b.break_length * b.break_length;
      u_rest[c] = c == 0 ? 0.0 : b.law.potential(b.rest_length);
    }
  }
};

} // namespace pm
