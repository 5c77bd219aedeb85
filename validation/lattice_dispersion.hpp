// Plane waves in the hex2d lattice with nearest-neighbour springs: the dynamical matrix
//   D(q) = (k/m) sum_{j=1..3} 2 (1 - cos(q . a_j)) e_j e_j^T,   omega^2 = eig D(q)
// (a_j = r0 e_j the three bond vectors at 0, 60 and 120 degrees; the other three are -a_j),
// its long-wave limit c_L^2 = 9 k r0^2 / (8 m), c_T^2 = 3 k r0^2 / (8 m), and the spectrum of
// a pulse so a user sees whether the pulse's wavelengths are in the lattice's
// non-dispersive range. Along y (across the rows) both branches are those of a chain of rows
// at spacing h = sqrt(3)/2 r0: omega = omega_0 |sin(q h / 2)|, c(q)/c = sin(q h/2)/(q h/2).
#pragma once

#include <functional>
#include <vector>

namespace validation {

struct HexSprings {
  double k = 0;    // nearest-neighbour stiffness at rest [N/m]
  double mass = 0; // particle mass [kg]
  double r0 = 0;   // spacing [m]
};

// Angular frequencies [1/s] of the branch polarised closest to the propagation direction
// (longitudinal) and the other one (transverse), at wave vector q [1/m].
struct Branches {
  double longitudinal = 0, transverse = 0;
};
Branches hex_branches(const HexSprings& s, double qx, double qy);

// Long-wave speeds of the same springs [m/s] (isotropic: the same in every direction).
double hex_long_wave_cL(const HexSprings& s);
double hex_long_wave_cT(const HexSprings& s);

// Phase speed omega/q over the long-wave speed, per branch, for wavelength lambda [m] along
// the direction at `angle` [rad] from the x axis (the rows).
struct SpeedRatio {
  double wavelength = 0; // [m]
  double longitudinal = 0, transverse = 0;
};
SpeedRatio hex_speed_ratio(const HexSprings& s, double angle, double wavelength);

// The shortest wavelength [m] from which on (all longer ones too) the branch's phase speed is
// within `tolerance` (relative) of its long-wave speed. Bisection on the monotone ratio.
double wavelength_within(const HexSprings& s, double angle, bool longitudinal, double tolerance);

// Energy spectrum of a pulse v(t) on [t0, t1] (zero outside): frequencies [Hz] below which
// the fractions 0.5 and 0.99 of int |V(f)|^2 df lie (Parseval: the total is int v^2 dt / 2
// over f > 0), and the spectral peak (0 for a one-signed pulse).
struct PulseSpectrum {
  double f50 = 0, f99 = 0, f_peak = 0; // [Hz]
  double parseval_error = 0;           // |numeric total - Parseval| / Parseval (quadrature check)
};
PulseSpectrum pulse_spectrum(const std::function<double(double)>& v, double t0, double t1);

} // namespace validation
