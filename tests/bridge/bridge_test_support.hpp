// Shared materials and helpers for the bridge tests.
#pragma once

#include <cmath>

#include "bridge/lattice_material.hpp"

namespace bt {

constexpr double r0 = 0.002;              // [m]
constexpr double k = 8.660254037844386e7; // [N/m]: E = 2 k / (sqrt(3) t) = 50 GPa at t = r0
constexpr double rho = 2700;              // [kg/m^3]

inline bridge::LatticeMaterial hex(int p = 7, int q = 14,
                                   pm::BreakRule rule = pm::BreakRule::PeakForce, double s = 0) {
  return bridge::make_hex_material(p, q, k, r0, r0, rho, rule, s);
}
inline bridge::LatticeMaterial bcc(double ratio = 0.5, int p = 7, int q = 14, int p2 = 7,
                                   int q2 = 14, pm::BreakRule rule = pm::BreakRule::PeakForce,
                                   double s = 0) {
  return bridge::make_bcc_material(p, q, k, p2, q2, ratio * k, r0, rho, rule, s);
}

inline double rel(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

} // namespace bt
