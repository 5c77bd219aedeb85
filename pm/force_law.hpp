// The bond force law F(r) = -G/r^p + H/r^q and its closed-form consequences.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace pm {

// r^-n for a compile-time n, by repeated multiplication (no std::pow in kernels). T is double
// or a SIMD vector of doubles (the bond kernel's AVX-512 path), so the formula exists once.
template <int N, class T> inline T inv_pow(T inv_r) {
  static_assert(N >= 0);
  if constexpr (N == 0) {
    return 1.0;
  } else if constexpr (N == 1) {
    return inv_r;
  } else if constexpr (N % 2 == 0) {
    const T h = inv_pow<N / 2>(inv_r);
    return h * h;
  } else {
    return inv_r * inv_pow<N - 1>(inv_r);
  }
}

// r^-n for a run-time n in [0, 31], square-and-multiply with selects only, so a loop over
// bonds of different laws still vectorises.
inline double inv_pow_runtime(double inv_r, int n) {
  double acc = 1.0;
  double base = inv_r;
  for (int bit = 0; bit < 5; ++bit) {
    acc *= ((n >> bit) & 1) ? base : 1.0;
    base *= base;
  }
  return acc;
}

// One bond law. Sign convention: F > 0 repulsive, F < 0 attractive [N].
// G [N m^p], H [N m^q]. The potential U(r) = -G/((p-1) r^(p-1)) + H/((q-1) r^(q-1)) [J]
// satisfies F = -dU/dr and U(inf) = 0 (requires p > 1).
struct PowerLaw {
  int p = 7;
  int q = 14;
  double G = 0.0;
  double H = 0.0;

  // The law with stiffness k [N/m] at rest length r0 [m]: k = (q-p) G / r0^(p+1), H = G r0^(q-p).
  static PowerLaw from_stiffness(int p, int q, double k, double r0) {
    validate_exponents(p, q);
    PowerLaw law;
    law.p = p;
    law.q = q;
    law.G = k * std::pow(r0, p + 1) / (q - p);
    law.H = law.G * std::pow(r0, q - p);
    return law;
  }
  // The law with attraction coefficient G, in equilibrium at r0: H = G r0^(q-p).
  static PowerLaw from_G(int p, int q, double G, double r0) {
    validate_exponents(p, q);
    PowerLaw law;
    law.p = p;
    law.q = q;
    law.G = G;
    law.H = G * std::pow(r0, q - p);
    return law;
  }
  static void validate_exponents(int p, int q) {
    if (p < 2 || q <= p || q > 30)
      throw std::invalid_argument(
          "force law exponents must satisfy 2 <= p < q <= 30, got (p, q) = (" + std::to_string(p) +
          ", " + std::to_string(q) + ")");
  }

  double force(double r) const { return -G / std::pow(r, p) + H / std::pow(r, q); }
  double potential(double r) const {
    return -G / ((p - 1) * std::pow(r, p - 1)) + H / ((q - 1) * std::pow(r, q - 1));
  }
  // dF/dr [N/m]; the bond stiffness is k(r) = -dF/dr.
  double force_derivative(double r) const {
    return p * G / std::pow(r, p + 1) - q * H / std::pow(r, q + 1);
  }
  double stiffness(double r) const { return -force_derivative(r); }
  // Equilibrium length F(r0) = 0: r0 = (H/G)^(1/(q-p)) [m].
  double rest_length() const { return std::pow(H / G, 1.0 / (q - p)); }
  // Distance of peak attraction, dF/dr = 0: r_m = r0 (q/p)^(1/(q-p)) [m].
  double peak_distance() const { return rest_length() * std::pow(double(q) / p, 1.0 / (q - p)); }
  // Peak attractive force magnitude F_max = (G/r_m^p)(q-p)/q [N].
  double peak_force() const { return G / std::pow(peak_distance(), p) * (q - p) / q; }
  // Well depth U(inf) - U(r0) = G (q-p) / ((p-1)(q-1) r0^(p-1)) [J].
  double well_depth() const {
    return G * (q - p) / ((p - 1.0) * (q - 1.0) * std::pow(rest_length(), p - 1));
  }
};

// F(r)/r for compile-time exponents, from 1/r: -G r^-(p+1) + H r^-(q+1) [N/m].
template <int P, int Q> struct FixedExponents {
  static constexpr bool fixed = true;
  template <class T> static T force_over_r(T inv_r, T G, T H, int /*p*/, int /*q*/) {
    return -G * inv_pow<P + 1>(inv_r) + H * inv_pow<Q + 1>(inv_r);
  }
  static double potential(double inv_r, double G, double H, int, int) {
    return -G / (P - 1) * inv_pow<P - 1>(inv_r) + H / (Q - 1) * inv_pow<Q - 1>(inv_r);
  }
};

// The (p, q) pairs with compile-time kernels: the paper's (7,14), (3,5), (5,10), (2,10) and
// LJ 12-6's force (7,13). A bond class's "exponent group" is its pair's index here, or
// kRuntimeGroup for any other pair (square-and-multiply with run-time exponents). The bond
// kernel picks FixedExponents<P, Q> per group (bond_forces.cpp), so one run can mix laws.
struct ExponentPair {
  int p, q;
};
inline constexpr ExponentPair kCompiledExponents[] = {{7, 14}, {3, 5}, {5, 10}, {2, 10}, {7, 13}};
inline constexpr int kCompiledGroups =
    int(sizeof kCompiledExponents / sizeof kCompiledExponents[0]);
inline constexpr int kRuntimeGroup = kCompiledGroups;
constexpr int exponent_group(int p, int q) {
  for (int g = 0; g < kCompiledGroups; ++g)
    if (kCompiledExponents[g].p == p && kCompiledExponents[g].q == q)
      return g;
  return kRuntimeGroup;
}

// The same for exponents known only at run time (a run mixing several (p, q)).
struct RuntimeExponents {
  static constexpr bool fixed = false;
  static double force_over_r(double inv_r, double G, double H, int p, int q) {
    return -G * inv_pow_runtime(inv_r, p + 1) + H * inv_pow_runtime(inv_r, q + 1);
  }
  static double potential(double inv_r, double G, double H, int p, int q) {
    return -G / (p - 1) * inv_pow_runtime(inv_r, p - 1) +
           H / (q - 1) * inv_pow_runtime(inv_r, q - 1);
  }
};

} // namespace pm
