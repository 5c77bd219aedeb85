// Material factories and the 3-D Voigt stiffness of a Material (no deal.II).
#include "fem_reference/material.hpp"

#include <cmath>
#include <string>

#include "pm/errors.hpp"

namespace fem {

Material Material::isotropic(double E, double nu, double density) {
  Material m;
  m.kind = Kind::Isotropic;
  m.E = E;
  m.nu = nu;
  m.density = density;
  return m;
}

Material Material::cubic(double C11, double C12, double C44, double density) {
  Material m;
  m.kind = Kind::Cubic;
  m.C11 = C11;
  m.C12 = C12;
  m.C44 = C44;
  m.density = density;
  return m;
}

VoigtMatrix voigt_stiffness(const Material& m) {
  VoigtMatrix C{};
  double c11 = 0, c12 = 0, c44 = 0;
  if (m.kind == Material::Kind::Isotropic) {
    if (!(m.E > 0) || !(m.nu > -1 && m.nu < 0.5))
      throw pm::ModelError("fem material: need E > 0 and -1 < nu < 1/2, got E = " +
                           std::to_string(m.E) + ", nu = " + std::to_string(m.nu));
    const double lambda = m.E * m.nu / ((1 + m.nu) * (1 - 2 * m.nu));
    const double mu = m.E / (2 * (1 + m.nu));
    c11 = lambda + 2 * mu;
    c12 = lambda;
    c44 = mu;
  } else {
    // Born stability of a cubic crystal: C11 - C12 > 0, C11 + 2 C12 > 0, C44 > 0.
    if (!(m.C11 - m.C12 > 0 && m.C11 + 2 * m.C12 > 0 && m.C44 > 0))
      throw pm::ModelError(
          "fem material: cubic constants violate Born stability (C11 = " + std::to_string(m.C11) +
          ", C12 = " + std::to_string(m.C12) + ", C44 = " + std::to_string(m.C44) + ")");
    c11 = m.C11;
    c12 = m.C12;
    c44 = m.C44;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      C[i][j] = (i == j) ? c11 : c12;
    C[i + 3][i + 3] = c44;
  }
  return C;
}

VoigtMatrix plane_stress(const VoigtMatrix& C) {
  // sigma_zz = 0 condenses eps_zz out: C'_ab = C_ab - C_a2 C_2b / C_22.
  VoigtMatrix R = C;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b)
      R[a][b] = (a == 2 || b == 2) ? 0.0 : C[a][b] - C[a][2] * C[2][b] / C[2][2];
  return R;
}

} // namespace fem
