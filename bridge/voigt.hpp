// Voigt index maps: 2-D (xx, yy, xy), 3-D (xx, yy, zz, yz, xz, xy). Strains in Voigt form
// carry engineering shears (gamma_xy = 2 e_xy); stresses carry tensor components.
#pragma once

#include <array>
#include <utility>

namespace bridge {

inline int voigt_size(int dim) {
  return dim == 2 ? 3 : 6;
}

// (i, j) of Voigt index I.
inline std::pair<int, int> voigt_pair(int dim, int I) {
  static constexpr std::array<std::pair<int, int>, 3> two{{{0, 0}, {1, 1}, {0, 1}}};
  static constexpr std::array<std::pair<int, int>, 6> three{
      {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}}};
  return dim == 2 ? two[I] : three[I];
}

} // namespace bridge
