// Trend tables of the hex2d lattice as CSV: E (and nu, c_L, ideal strengths) versus (p, q),
// versus r0, and versus domain size (finite-specimen modulus, finite_specimen.hpp).
//   sweep = pq_fixed_k    every (p, q) at the same k: E is (p, q)-independent, strength is not
//   sweep = pq_fixed_U0   every (p, q) at the same well depth U0 (bond energy, as when mapping
//                         one MD epsilon): k = U0 (p-1)(q-1) / r0^2, so E ~ (p-1)(q-1)
//   sweep = r0_fixed_G    (7, 14) at the G of the base case, t = r0: E ~ r0^-(p+2)
//   sweep = r0_fixed_k    (7, 14) at the base k, t = r0: E ~ 1 / r0
//   sweep = size_y        square specimens of nx sites per row pulled across the rows:
//                         E_eff / E -> 1 from below as nx grows
//   sweep = size_x        the same pulled along the rows: E_eff = E for every size
#pragma once

#include <ostream>
#include <utility>
#include <vector>

namespace bridge {

struct SweepOptions {
  double k = 8.660254037844386e7; // base stiffness [N/m]: E = 50 GPa at r0 = t = 0.2 cm
  double r0 = 0.002;              // base spacing [m]
  double density = 2700;          // [kg/m^3]
  std::vector<std::pair<int, int>> pq{{7, 14}, {5, 10}, {2, 10}, {3, 5}, {7, 13}, {6, 12}, {4, 8}};
  std::vector<double> r0_values{0.0005, 0.001, 0.002, 0.004, 0.008};
  std::vector<int> sizes{4, 8, 16, 32, 64, 128};
};

void write_sweep_csv(const SweepOptions& o, std::ostream& out);

} // namespace bridge
