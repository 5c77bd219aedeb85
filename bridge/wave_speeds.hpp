// Long-wavelength wave speeds from the Christoffel matrix
//   Gamma_ik(n) = C_ijkl n_j n_l / rho,  eigenvalues c^2 [m^2/s^2].
// 2-D (hex, isotropic): c_L = sqrt((lambda + 2 mu)/rho), c_T = sqrt(mu/rho), c_L/c_T = sqrt(3)
// (C and rho both in the 3-D reading; the 2-D reading C t over rho t gives the same speeds).
// 3-D cubic: [100] c_L^2 = C11/rho, c_T^2 = C44/rho (twice);
//            [110] c_L^2 = (C11 + C12 + 2 C44)/(2 rho), c_T^2 = C44/rho, (C11 - C12)/(2 rho);
//            [111] c_L^2 = (C11 + 2 C12 + 4 C44)/(3 rho), c_T^2 = (C11 - C12 + C44)/(3 rho)
//            (twice).
#pragma once

#include <Eigen/Dense>

namespace bridge {

struct WaveSpeeds {
  Eigen::Vector3d direction;  // unit propagation direction
  double longitudinal = 0;    // [m/s] (quasi-)longitudinal: polarization closest to n
  double transverse_fast = 0; // [m/s]
  double transverse_slow = 0; // [m/s] (2-D: equal to transverse_fast)
};

// C: Voigt stiffness [Pa] (3x3 for 2-D, 6x6 for 3-D); rho [kg/m^3]; n need not be unit.
WaveSpeeds wave_speeds(const Eigen::MatrixXd& C, double rho, const Eigen::Vector3d& n);

} // namespace bridge
