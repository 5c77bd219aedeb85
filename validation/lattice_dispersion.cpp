#include "validation/lattice_dispersion.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace validation {

Branches hex_branches(const HexSprings& s, double qx, double qy) {
  // D = (k/m) sum_j 2 (1 - cos(q . a_j)) e_j e_j^T over the bonds at 0, 60, 120 degrees.
  double dxx = 0, dxy = 0, dyy = 0;
  for (int j = 0; j < 3; ++j) {
    const double a = j * std::numbers::pi / 3;
    const double ex = std::cos(a), ey = std::sin(a);
    const double w = 2 * (1 - std::cos(s.r0 * (qx * ex + qy * ey)));
    dxx += w * ex * ex;
    dxy += w * ex * ey;
    dyy += w * ey * ey;
  }
  const double km = s.k / s.mass;
  dxx *= km, dxy *= km, dyy *= km;
  // Eigenvalues of the symmetric 2x2 and the eigenvector of the larger.
  const double mean = (dxx + dyy) / 2, diff = (dxx - dyy) / 2;
  const double rad = std::sqrt(diff * diff + dxy * dxy);
  const double l1 = mean + rad, l2 = std::max(mean - rad, 0.0);
  // Eigenvector of l1: (dxy, l1 - dxx) or (l1 - dyy, dxy), whichever is longer (one of them
  // vanishes when D is diagonal, e.g. q along a lattice axis).
  double vx = dxy, vy = l1 - dxx;
  if (std::hypot(l1 - dyy, dxy) > std::hypot(vx, vy))
    vx = l1 - dyy, vy = dxy;
  if (vx == 0 && vy == 0) // l1 = l2: isotropic point, either labelling is right
    vx = qx, vy = qy;
  const double qn = std::hypot(qx, qy);
  const double cos_l1 = qn > 0 ? std::abs(vx * qx + vy * qy) / (std::hypot(vx, vy) * qn) : 1;
  Branches b;
  // The branch polarised closest to q is the longitudinal one.
  if (cos_l1 >= std::sqrt(0.5))
    b.longitudinal = std::sqrt(l1), b.transverse = std::sqrt(l2);
  else
    b.longitudinal = std::sqrt(l2), b.transverse = std::sqrt(l1);
  return b;
}

double hex_long_wave_cL(const HexSprings& s) {
  return s.r0 * std::sqrt(9 * s.k / (8 * s.mass));
}
double hex_long_wave_cT(const HexSprings& s) {
  return s.r0 * std::sqrt(3 * s.k / (8 * s.mass));
}

SpeedRatio hex_speed_ratio(const HexSprings& s, double angle, double wavelength) {
  const double q = 2 * std::numbers::pi / wavelength;
  const Branches b = hex_branches(s, q * std::cos(angle), q * std::sin(angle));
  SpeedRatio r;
  r.wavelength = wavelength;
  r.longitudinal = b.longitudinal / q / hex_long_wave_cL(s);
  r.transverse = b.transverse / q / hex_long_wave_cT(s);
  return r;
}

double wavelength_within(const HexSprings& s, double angle, bool longitudinal, double tolerance) {
  auto err = [&](double lambda) {
    const SpeedRatio r = hex_speed_ratio(s, angle, lambda);
    return std::abs(1 - (longitudinal ? r.longitudinal : r.transverse));
  };
  // The ratio falls monotonically from 1 as lambda shrinks to the zone edge (2 r0 or more).
  double lo = 2 * s.r0, hi = 1e4 * s.r0;
  if (err(hi) > tolerance)
    throw std::invalid_argument("wavelength_within: tolerance below the long-wave error");
  if (err(lo) <= tolerance)
    return lo;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * s.r0; ++i) {
    const double mid = (lo + hi) / 2;
    (err(mid) > tolerance ? lo : hi) = mid;
  }
  return hi;
}

PulseSpectrum pulse_spectrum(const std::function<double(double)>& v, double t0, double t1) {
  if (!(t1 > t0))
    throw std::invalid_argument("pulse_spectrum: empty support");
  // Samples of v on [t0, t1] (trapezoid weights), V(f) = int v e^{-2 pi i f t} dt.
  const int n = 1000;
  const double dt = (t1 - t0) / n;
  std::vector<double> t(n + 1), w(n + 1);
  double parseval = 0;
  for (int i = 0; i <= n; ++i) {
    t[i] = t0 + i * dt;
    const double wi = (i == 0 || i == n) ? dt / 2 : dt;
    w[i] = v(t[i]) * wi;
    parseval += v(t[i]) * v(t[i]) * wi;
  }
  parseval /= 2; // int_0^inf |V|^2 df
  // |V(f)|^2 on f in [0, 40/T]: for a pulse with continuous v (a table) |V|^2 falls at
  // least as f^-4, so the tail beyond 40/T is below 1e-5 of the total.
  const double T = t1 - t0;
  const int nf = 4000;
  const double df = 40 / T / nf;
  std::vector<double> e(nf + 1);
  double fpk = 0, epk = -1;
  for (int k = 0; k <= nf; ++k) {
    const double f = k * df;
    std::complex<double> V = 0;
    for (int i = 0; i <= n; ++i)
      V += w[i] * std::polar(1.0, -2 * std::numbers::pi * f * t[i]);
    e[k] = std::norm(V);
    if (e[k] > epk)
      epk = e[k], fpk = f;
  }
  std::vector<double> cum(nf + 1, 0);
  for (int k = 1; k <= nf; ++k)
    cum[k] = cum[k - 1] + (e[k] + e[k - 1]) / 2 * df;
  auto freq_at = [&](double frac) {
    const double target = frac * cum[nf];
    const auto it = std::lower_bound(cum.begin(), cum.end(), target);
    const std::size_t k = std::max<std::size_t>(1, it - cum.begin());
    const double a = cum[k - 1], b = cum[k];
    return (static_cast<double>(k - 1) + (b > a ? (target - a) / (b - a) : 0)) * df;
  };
  PulseSpectrum out;
  out.f50 = freq_at(0.5);
  out.f99 = freq_at(0.99);
  out.f_peak = fpk;
  out.parseval_error = parseval > 0 ? std::abs(cum[nf] - parseval) / parseval : 0;
  return out;
}

} // namespace validation
