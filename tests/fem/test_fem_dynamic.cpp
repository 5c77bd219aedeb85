// Explicit elastodynamics against wave theory: a pulse in a laterally constrained strip,
// energy conservation of the undamped scheme, and P and S fronts from a 2-D point load.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "fem_reference/elastic_model.hpp"

namespace {

using fem::Point;
using fem::Vector;
constexpr double pi = std::numbers::pi;

fem::Group box_group(const std::string& name, Point lo, Point hi,
                     fem::Group::Select sel = fem::Group::Select::Faces) {
  return {name,
          [lo, hi](const Point& x, double tol) {
            for (int d = 0; d < 3; ++d)
              if (x[d] < lo[d] - tol || x[d] > hi[d] + tol)
                return false;
            return true;
          },
          sel};
}

fem::Dirichlet fix(const std::string& g, std::array<bool, 3> comps) {
  return {g, comps, [](const Point&, double) { return Vector{0, 0, 0}; }};
}

// Time of the maximum of series y(t) in [t_lo, t_hi], refined by a parabola through the
// three samples around it [s].
double peak_time(const std::vector<double>& t, const std::vector<double>& y, double t_lo,
                 double t_hi) {
  std::size_t k = 0;
  double best = -1e300;
  for (std::size_t i = 1; i + 1 < t.size(); ++i)
    if (t[i] >= t_lo && t[i] <= t_hi && y[i] > best) {
      best = y[i];
      k = i;
    }
  const double ym = y[k - 1], y0 = y[k], yp = y[k + 1];
  const double denom = ym - 2 * y0 + yp;
  const double shift = denom != 0 ? 0.5 * (ym - yp) / denom : 0.0;
  return t[k] + shift * (t[k + 1] - t[k]);
}

// A strip [0, 1.5] x [0, 0.02] in plane stress with rollers (u_y = 0) on both long edges is
// in uniaxial strain across: the pulse travels at c = sqrt(E / (rho (1 - nu^2))). The left
// end is driven by v(t) = v0 sin^2(pi t / T) for t < T (c T = 0.2 m, 40 elements).
TEST(FemDynamic, PulseTravelsAtThePlaneStressStripSpeed) {
  const double E = 2e11, nu = 0.25, rho = 8000, v0 = 1.0;
  const double c = std::sqrt(E / (rho * (1 - nu * nu)));
  const double T = 0.2 / c;
  fem::Problem p;
  p.dim = 2;
  p.thickness = 0.01;
  p.mesh.kind = fem::MeshSpec::Kind::Box;
  p.mesh.lo = {0, 0, 0};
  p.mesh.hi = {1.5, 0.02, 0};
  p.mesh.cells = {300, 4, 1};
  p.materials = {fem::Material::isotropic(E, nu, rho)};
  p.groups = {box_group("left", {0, 0, 0}, {0, 0.02, 0}),
              box_group("bottom", {0, 0, 0}, {1.5, 0, 0}),
              box_group("top", {0, 0.02, 0}, {1.5, 0.02, 0})};
  const fem::VectorField drive = [=](const Point&, double t) {
    // u(t) = integral of v: v0 (t/2 - T/(4 pi) sin(2 pi t / T)), then v0 T / 2.
    const double u =
        t < T ? v0 * (0.5 * t - T / (4 * pi) * std::sin(2 * pi * t / T)) : 0.5 * v0 * T;
    return Vector{u, 0, 0};
  };
  p.dirichlet = {{"left", {true, false, false}, drive},
                 fix("bottom", {false, true, false}),
                 fix("top", {false, true, false})};
  auto model = fem::make_model(p, {});
  fem::DynamicOptions opt;
  opt.end_time = 1.3 / c;
  const double x1 = 0.4, x2 = 0.9;
  opt.probes = {{x1, 0.01, 0}, {x2, 0.01, 0}};
  const auto res = model->run_dynamic(opt);
  std::vector<double> v1, v2;
  for (const auto& row : res.probes) {
    v1.push_back(row[0].v[0]);
    v2.push_back(row[1].v[0]);
  }
  const double t1 = peak_time(res.time, v1, 0, opt.end_time);
  const double t2 = peak_time(res.time, v2, 0, opt.end_time);
  const double speed = (x2 - x1) / (t2 - t1);
  std::printf("strip pulse: c_h = %.2f m/s, c = %.2f m/s (%+.3f %%), dt = %.3e s (bound %.3e), "
              "%lu steps, peak v %.4f m/s\n",
              speed, c, 100 * (speed / c - 1), res.dt, res.dt_bound, res.steps,
              *std::max_element(v2.begin(), v2.end()));
  EXPECT_NEAR(speed / c, 1.0, 0.005);
  // The peak arrives undistorted in amplitude (a 1-D wave carries v0).
  EXPECT_NEAR(*std::max_element(v2.begin(), v2.end()), v0, 0.02 * v0);
  // Arrival time itself: pulse centre at T/2 + x/c.
  EXPECT_NEAR(t2, 0.5 * T + x2 / c, 0.005 * x2 / c);
}

// Undamped central differences conserve energy up to an O(dt^2) oscillation: the first mode
// of a fixed-free strip (u_x = 0 at x = 0, rollers on the edges), started with the velocity
// v0 sin(pi x / (2 L)), keeps K + U within a small band that shrinks 4x when dt halves.
double energy_band(double safety) {
  const double E = 1e9, nu = 0.25, rho = 1000, L = 1.0, v0 = 1e-3;
  fem::Problem p;
  p.dim = 2;
  p.plane = fem::PlaneModel::PlaneStrain;
  p.mesh.kind = fem::MeshSpec::Kind::Box;
  p.mesh.lo = {0, 0, 0};
  p.mesh.hi = {L, 0.05, 0};
  p.mesh.cells = {40, 2, 1};
  p.materials = {fem::Material::isotropic(E, nu, rho)};
  p.groups = {box_group("left", {0, 0, 0}, {0, 0.05, 0}), box_group("bottom", {0, 0, 0}, {L, 0, 0}),
              box_group("top", {0, 0.05, 0}, {L, 0.05, 0}),
              box_group("all", {0, 0, 0}, {L, 0.05, 0}, fem::Group::Select::Nodes)};
  p.dirichlet = {fix("left", {true, false, false}), fix("bottom", {false, true, false}),
                 fix("top", {false, true, false})};
  p.initial_velocities = {{"all", {true, false, false}, [=](const Point& x, double) {
                             return Vector{v0 * std::sin(pi * x[0] / (2 * L)), 0, 0};
                           }}};
  auto model = fem::make_model(p, {});
  const double c = std::sqrt(E * (1 - nu) / (rho * (1 + nu) * (1 - 2 * nu)));
  fem::DynamicOptions opt;
  opt.end_time = 4 * L / c; // one period of the first mode
  opt.safety = safety;
  const auto res = model->run_dynamic(opt);
  const double e0 = res.kinetic[0] + res.strain[0];
  double band = 0;
  for (std::size_t i = 0; i < res.time.size(); ++i)
    band = std::max(band, std::abs(res.kinetic[i] + res.strain[i] - e0) / e0);
  // The strain energy really takes over a quarter period in (the mode is excited).
  const double max_strain = *std::max_element(res.strain.begin(), res.strain.end());
  EXPECT_GT(max_strain, 0.95 * e0);
  EXPECT_NEAR(res.work.back(), 0.0, 1e-12 * e0); // fixed supports do no work
  return band;
}

TEST(FemDynamic, EnergyIsConservedToSecondOrder) {
  const double b1 = energy_band(0.8), b2 = energy_band(0.4);
  std::printf("energy band: %.3e at 0.8 of the bound, %.3e at 0.4 (ratio %.2f)\n", b1, b2, b1 / b2);
  EXPECT_LT(b1, 1e-3);
  EXPECT_NEAR(b1 / b2, 4.0, 0.5);
}

// A horizontal point force F(t) = F0 sin^2(pi t / T) at the centre of a square plane-strain
// plate: along the force line the P wave carries u_x, across it the S wave does. Peak times
// at two distances (2 and 4 P wavelengths c_P T) give the front speeds
// c_P = sqrt((lambda + 2 mu)/rho), c_S = sqrt(mu/rho); the plate is large enough that no
// reflection reaches the probes first.
TEST(FemDynamic, PointLoadFrontsTravelAtPAndSSpeeds) {
  const double E = 1e9, nu = 0.25, rho = 1000;
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  const double cP = std::sqrt((lambda + 2 * mu) / rho), cS = std::sqrt(mu / rho);
  const double T = 0.15 / cS;
  fem::Problem p;
  p.dim = 2;
  p.plane = fem::PlaneModel::PlaneStrain;
  p.mesh.kind = fem::MeshSpec::Kind::Box;
  p.mesh.lo = {-1.6, -1.6, 0};
  p.mesh.hi = {1.6, 1.6, 0};
  p.mesh.cells = {320, 320, 1};
  p.materials = {fem::Material::isotropic(E, nu, rho)};
  p.groups = {box_group("source", {0, 0, 0}, {0, 0, 0}, fem::Group::Select::Nodes)};
  fem::Load load;
  load.group = "source";
  load.kind = fem::Load::Kind::TotalForce;
  load.force = [=](double t) {
    const double s = t < T ? std::sin(pi * t / T) : 0.0;
    return Vector{1e3 * s * s, 0, 0};
  };
  p.loads = {load};
  auto model = fem::make_model(p, {});
  fem::DynamicOptions opt;
  const double r1 = 0.5, r2 = 1.0;
  opt.end_time = r2 / cS + 1.5 * T; // before any reflection returns to the probes
  opt.probes = {{r1, 0, 0}, {r2, 0, 0}, {0, r1, 0}, {0, r2, 0}};
  const auto res = model->run_dynamic(opt);
  std::vector<std::vector<double>> vx(4);
  for (const auto& row : res.probes)
    for (int k = 0; k < 4; ++k)
      vx[k].push_back(std::abs(row[k].v[0]));
  // P: the first arrival on the force line (window ends half-way to the S arrival).
  const double tP1 = peak_time(res.time, vx[0], 0, 0.5 * (r1 / cP + r1 / cS) + 0.5 * T);
  const double tP2 = peak_time(res.time, vx[1], 0, 0.5 * (r2 / cP + r2 / cS) + 0.5 * T);
  const double tS1 = peak_time(res.time, vx[2], 0, opt.end_time);
  const double tS2 = peak_time(res.time, vx[3], 0, opt.end_time);
  const double cP_h = (r2 - r1) / (tP2 - tP1), cS_h = (r2 - r1) / (tS2 - tS1);
  std::printf("point load: c_P %.1f (exact %.1f, %+.2f %%), c_S %.1f (exact %.1f, %+.2f %%), %lu "
              "steps, %zu DoFs\n",
              cP_h, cP, 100 * (cP_h / cP - 1), cS_h, cS, 100 * (cS_h / cS - 1), res.steps,
              model->mesh_stats().dofs);
  EXPECT_NEAR(cP_h / cP, 1.0, 0.02);
  EXPECT_NEAR(cS_h / cS, 1.0, 0.02);
}

} // namespace
