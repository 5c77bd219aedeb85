// Stiffness of a Material as a 6 x 6 Voigt matrix (xx, yy, zz, yz, xz, xy; engineering shear
// strains), and its plane-stress condensation.
#pragma once

#include <array>

#include "fem_reference/problem.hpp"

namespace fem {

using VoigtMatrix = std::array<std::array<double, 6>, 6>; // [Pa]

// Isotropic: C11 = lambda + 2 mu, C12 = lambda, C44 = mu with lambda = E nu/((1+nu)(1-2nu)),
// mu = E/(2(1+nu)). Cubic: as given, axes along x, y, z. Throws pm::ModelError if unstable.
VoigtMatrix voigt_stiffness(const Material& m);
// sigma_zz = 0: rows and columns of zz removed by static condensation (zz entries set to 0).
VoigtMatrix plane_stress(const VoigtMatrix& C);

} // namespace fem
