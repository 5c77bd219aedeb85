// Static linear elasticity against closed-form solutions: uniaxial bar (exact for Q1), cubic
// cube against the compliance, Kirsch plate with a hole, Lame thick cylinder; reactions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "fem_reference/elastic_model.hpp"
#include "pm/errors.hpp"

namespace {

using fem::Point;
using fem::Vector;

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

// A 2-D bar [0, L] x [0, H] of thickness t pulled by a total force F at x = L, held by
// rollers at x = 0 and a pin at the origin: u_x = F x / (E A), u_y = -nu F y / (E A).
TEST(FemStatic, BarInTensionIsExactForQ1) {
  const double L = 2.0, H = 0.5, t = 0.1, E = 2e11, nu = 0.3, F = 1e6;
  for (auto solver : {fem::StaticOptions::Solver::Direct, fem::StaticOptions::Solver::Iterative}) {
    fem::Problem p;
    p.dim = 2;
    p.thickness = t;
    p.mesh.kind = fem::MeshSpec::Kind::Box;
    p.mesh.lo = {0, 0, 0};
    p.mesh.hi = {L, H, 0};
    p.mesh.cells = {8, 2, 1};
    p.materials = {fem::Material::isotropic(E, nu)};
    p.groups = {box_group("left", {0, 0, 0}, {0, H, 0}), box_group("right", {L, 0, 0}, {L, H, 0}),
                box_group("pin", {0, 0, 0}, {0, 0, 0}, fem::Group::Select::Nodes)};
    p.dirichlet = {fix("left", {true, false, false}), fix("pin", {false, true, false})};
    fem::Load load;
    load.group = "right";
    load.kind = fem::Load::Kind::TotalForce;
    load.force = [F](double) { return Vector{F, 0, 0}; };
    p.loads = {load};
    auto model = fem::make_model(p, {});
    fem::StaticOptions opt;
    opt.solver = solver;
    opt.relative_tolerance = 1e-12;
    const auto stats = model->solve_static(opt);
    const double A = H * t;
    for (Point x : {Point{L, H, 0}, Point{0.7, 0.3, 0}, Point{1.3, 0.1, 0}}) {
      const Vector u = model->displacement(x);
      EXPECT_NEAR(u[0], F * x[0] / (E * A), 1e-9 * F * L / (E * A)) << stats.solver;
      EXPECT_NEAR(u[1], -nu * F * x[1] / (E * A), 1e-9 * F * L / (E * A)) << stats.solver;
      const fem::Voigt s = model->stress(x);
      EXPECT_NEAR(s[0], F / A, 1e-8 * F / A);
      EXPECT_NEAR(s[1], 0, 1e-8 * F / A);
      EXPECT_NEAR(s[5], 0, 1e-8 * F / A);
    }
    // The supports balance the applied force to the solver tolerance.
    const auto r = model->reactions();
    ASSERT_EQ(r.size(), 3u);
    EXPECT_NEAR(r[0].force[0], -F, 1e-8 * F);
    EXPECT_NEAR(r[2].force[1], 0, 1e-8 * F);
    EXPECT_NEAR(r[1].force[0], 0, 1e-8 * F); // the loaded group is free: no reaction
  }
}

// 3-D unit cube with cubic constants under sigma_xx = S (rollers on the three low faces):
// eps_xx = S11 S, eps_yy = eps_zz = S12 S with S11 = (C11 + C12) / ((C11 - C12)(C11 + 2 C12)),
// S12 = -C12 / ((C11 - C12)(C11 + 2 C12)); and a homogeneous shear u = gamma y e_x gives
// sigma_xy = C44 gamma. Q1 is exact for both.
TEST(FemStatic, CubicCubeMatchesTheCompliance) {
  const double C11 = 6.25e10, C12 = 2.5e10, C44 = 2.5e10, S = 1e7;
  fem::Problem p;
  p.dim = 3;
  p.mesh.kind = fem::MeshSpec::Kind::Box;
  p.mesh.lo = {0, 0, 0};
  p.mesh.hi = {1, 1, 1};
  p.mesh.cells = {2, 2, 2};
  p.materials = {fem::Material::cubic(C11, C12, C44)};
  p.groups = {box_group("x0", {0, 0, 0}, {0, 1, 1}), box_group("y0", {0, 0, 0}, {1, 0, 1}),
              box_group("z0", {0, 0, 0}, {1, 1, 0}), box_group("x1", {1, 0, 0}, {1, 1, 1})};
  p.dirichlet = {fix("x0", {true, false, false}), fix("y0", {false, true, false}),
                 fix("z0", {false, false, true})};
  fem::Load load;
  load.group = "x1";
  load.kind = fem::Load::Kind::Traction;
  load.traction = [S](const Point&, const Vector& n, double) { return Vector{S * n[0], 0, 0}; };
  p.loads = {load};
  auto model = fem::make_model(p, {});
  model->solve_static({});
  const double det = (C11 - C12) * (C11 + 2 * C12);
  const double S11 = (C11 + C12) / det, S12 = -C12 / det;
  const Vector u = model->displacement({1, 1, 1});
  EXPECT_NEAR(u[0], S11 * S, 1e-9 * S11 * S);
  EXPECT_NEAR(u[1], S12 * S, 1e-9 * S11 * S);
  EXPECT_NEAR(u[2], S12 * S, 1e-9 * S11 * S);
  const fem::Voigt s = model->stress({0.3, 0.6, 0.8});
  EXPECT_NEAR(s[0], S, 1e-8 * S);
  for (int k = 1; k < 6; ++k)
    EXPECT_NEAR(s[k], 0, 1e-8 * S);
  EXPECT_NEAR(model->reactions()[0].force[0], -S, 1e-8 * S);

  const double gamma = 1e-4;
  fem::Problem q = p;
  q.groups = {box_group("all", {-1, -1, -1}, {2, 2, 2})};
  q.loads.clear();
  q.dirichlet = {{"all", {true, true, true}, [gamma](const Point& x, double) {
                    return Vector{gamma * x[1], 0, 0};
                  }}};
  auto shear = fem::make_model(q, {});
  shear->solve_static({});
  const fem::Voigt t = shear->stress({0.4, 0.5, 0.6});
  EXPECT_NEAR(t[5], C44 * gamma, 1e-8 * C44 * gamma);
  EXPECT_NEAR(t[0], 0, 1e-8 * C44 * gamma);
}

// Kirsch: infinite plate with a hole of radius a under remote sigma_xx = S, with
// kappa = (3 - nu)/(1 + nu) (plane stress) or 3 - 4 nu (plane strain), mu = E / (2 (1 + nu)):
//   u_x = a S/(8 mu) [ r/a (kappa + 1) cos t + 2 a/r ((1 + kappa) cos t + cos 3t) - 2 (a/r)^3 cos
//   3t ] u_y = a S/(8 mu) [ r/a (kappa - 3) sin t + 2 a/r ((1 - kappa) sin t + sin 3t) - 2 (a/r)^3
//   sin 3t ]
// imposed on the outer square; sigma_xx(0, a) = 3 S.
fem::VectorField kirsch(double a, double S, double E, double nu, fem::PlaneModel plane) {
  const double mu = E / (2 * (1 + nu));
  const double kappa = plane == fem::PlaneModel::PlaneStress ? (3 - nu) / (1 + nu) : 3 - 4 * nu;
  return [=](const Point& x, double) {
    const double r = std::hypot(x[0], x[1]), t = std::atan2(x[1], x[0]);
    const double c = a * S / (8 * mu), q = a / r;
    return Vector{c * (r / a * (kappa + 1) * std::cos(t) +
                       2 * q * ((1 + kappa) * std::cos(t) + std::cos(3 * t)) -
                       2 * q * q * q * std::cos(3 * t)),
                  c * (r / a * (kappa - 3) * std::sin(t) +
                       2 * q * ((1 - kappa) * std::sin(t) + std::sin(3 * t)) -
                       2 * q * q * q * std::sin(3 * t)),
                  0};
  };
}

fem::Problem kirsch_problem(double a, double W, const fem::VectorField& exact,
                            fem::PlaneModel plane) {
  fem::Problem p;
  p.dim = 2;
  p.plane = plane;
  p.thickness = 1;
  p.mesh.kind = fem::MeshSpec::Kind::PlateWithHole;
  p.mesh.radius = a;
  p.mesh.half_width = W;
  p.materials = {fem::Material::isotropic(1e9, 0.3)};
  p.groups = {{"outer", [W](const Point& x, double tol) {
                 return std::abs(x[0]) >= W - tol || std::abs(x[1]) >= W - tol;
               }}};
  p.dirichlet = {{"outer", {true, true, false}, exact}};
  return p;
}

struct Rates {
  std::vector<double> error;
  std::vector<double> rate;
};

Rates kirsch_rates(unsigned degree, unsigned levels, fem::PlaneModel plane, double* scf) {
  const double a = 0.5, W = 2.0, S = 1e6;
  const auto exact = kirsch(a, S, 1e9, 0.3, plane);
  Rates out;
  for (unsigned r = 0; r < levels; ++r) {
    fem::Discretisation d;
    d.degree = degree;
    d.refine = r + 1;
    auto model = fem::make_model(kirsch_problem(a, W, exact, plane), d);
    model->solve_static({});
    out.error.push_back(model->l2_error(exact, 0) / model->l2_norm(exact, 0));
    if (r > 0)
      out.rate.push_back(std::log2(out.error[r - 1] / out.error[r]));
    if (scf)
      *scf = model->stress({0, a * (1 + 1e-9), 0})[0] / S;
  }
  return out;
}

TEST(FemStatic, KirschPlateConvergesAtOptimalRates) {
  double scf1 = 0, scf2 = 0;
  const Rates q1 = kirsch_rates(1, 5, fem::PlaneModel::PlaneStress, &scf1);
  const Rates q2 = kirsch_rates(2, 4, fem::PlaneModel::PlaneStrain, &scf2);
  for (unsigned i = 0; i < q1.rate.size(); ++i)
    std::printf("Kirsch Q1 level %u: rel L2 error %.3e rate %.2f\n", i + 2, q1.error[i + 1],
                q1.rate[i]);
  for (unsigned i = 0; i < q2.rate.size(); ++i)
    std::printf("Kirsch Q2 level %u: rel L2 error %.3e rate %.2f\n", i + 2, q2.error[i + 1],
                q2.rate[i]);
  std::printf("Kirsch stress concentration: Q1 %.4f, Q2 %.4f (exact 3)\n", scf1, scf2);
  // L2 displacement error rate p + 1 on the finest pair.
  EXPECT_NEAR(q1.rate.back(), 2.0, 0.15);
  EXPECT_NEAR(q2.rate.back(), 3.0, 0.25);
  EXPECT_NEAR(scf2, 3.0, 0.03);
  EXPECT_NEAR(scf1, 3.0, 0.15);
}

// Lame: thick cylinder a < r < b under internal pressure P, C = P a^2 / (b^2 - a^2):
//   plane stress  u_r = C/E [ (1 - nu) r + (1 + nu) b^2 / r ]
//   plane strain  u_r = C (1 + nu)/E [ (1 - 2 nu) r + b^2 / r ]
// on a quarter ring with symmetry rollers; sigma_theta(a) = C (1 + b^2/a^2).
Rates lame_rates(unsigned degree, unsigned levels, fem::PlaneModel plane, double* hoop) {
  const double a = 1, b = 2, P = 1e6, E = 1e9, nu = 0.3;
  const double C = P * a * a / (b * b - a * a);
  const bool stress = plane == fem::PlaneModel::PlaneStress;
  const fem::VectorField exact = [=](const Point& x, double) {
    const double r = std::hypot(x[0], x[1]);
    const double ur = stress ? C / E * ((1 - nu) * r + (1 + nu) * b * b / r)
                             : C * (1 + nu) / E * ((1 - 2 * nu) * r + b * b / r);
    return Vector{ur * x[0] / r, ur * x[1] / r, 0};
  };
  Rates out;
  for (unsigned lvl = 0; lvl < levels; ++lvl) {
    fem::Problem p;
    p.dim = 2;
    p.plane = plane;
    p.mesh.kind = fem::MeshSpec::Kind::QuarterRing;
    p.mesh.radius = a;
    p.mesh.outer_radius = b;
    p.materials = {fem::Material::isotropic(E, nu)};
    p.groups = {
        {"x0", [](const Point& x, double tol) { return std::abs(x[0]) <= tol; }},
        {"y0", [](const Point& x, double tol) { return std::abs(x[1]) <= tol; }},
        {"bore", [a](const Point& x, double tol) { return std::hypot(x[0], x[1]) <= a + tol; }}};
    p.dirichlet = {fix("x0", {true, false, false}), fix("y0", {false, true, false})};
    fem::Load load;
    load.group = "bore";
    load.traction = [P](const Point&, const Vector& n, double) {
      return Vector{-P * n[0], -P * n[1], 0};
    };
    p.loads = {load};
    fem::Discretisation d;
    d.degree = degree;
    d.refine = lvl + 2;
    auto model = fem::make_model(p, d);
    model->solve_static({});
    out.error.push_back(model->l2_error(exact, 0) / model->l2_norm(exact, 0));
    if (lvl > 0)
      out.rate.push_back(std::log2(out.error[lvl - 1] / out.error[lvl]));
    const double s45 = std::sqrt(0.5) * a * (1 + 1e-9);
    const fem::Voigt s = model->stress({s45, s45, 0});
    // hoop stress at 45 degrees: sigma_tt = (sxx + syy)/2 - sxy
    if (hoop)
      *hoop = (0.5 * (s[0] + s[1]) - s[5]) / (C * (1 + b * b / (a * a)));
    // The rollers hold the resultant P a of the pressure on the quarter bore (per thickness).
    const auto r = model->reactions();
    EXPECT_NEAR(r[0].force[0], -P * a, 1e-6 * P * a);
    EXPECT_NEAR(r[1].force[1], -P * a, 1e-6 * P * a);
  }
  return out;
}

TEST(FemStatic, LameCylinderPlaneStressAndPlaneStrain) {
  for (auto plane : {fem::PlaneModel::PlaneStress, fem::PlaneModel::PlaneStrain}) {
    const char* name = plane == fem::PlaneModel::PlaneStress ? "plane stress" : "plane strain";
    double hoop1 = 0, hoop2 = 0;
    const Rates q1 = lame_rates(1, 3, plane, &hoop1);
    const Rates q2 = lame_rates(2, 3, plane, &hoop2);
    std::printf("Lame %s: Q1 rates %.2f %.2f (err %.2e), Q2 rates %.2f %.2f (err %.2e), "
                "hoop(a)/exact Q1 %.4f Q2 %.4f\n",
                name, q1.rate[0], q1.rate[1], q1.error.back(), q2.rate[0], q2.rate[1],
                q2.error.back(), hoop1, hoop2);
    EXPECT_NEAR(q1.rate.back(), 2.0, 0.15) << name;
    EXPECT_NEAR(q2.rate.back(), 3.0, 0.25) << name;
    EXPECT_NEAR(hoop2, 1.0, 0.01) << name;
  }
}

TEST(FemStatic, BadInputIsAModelError) {
  fem::Problem p;
  p.dim = 2;
  p.mesh.kind = fem::MeshSpec::Kind::Box;
  p.mesh.cells = {2, 2, 1};
  p.materials = {fem::Material::isotropic(1e9, 0.3)};
  p.groups = {box_group("nowhere", {5, 5, 0}, {6, 6, 0})};
  EXPECT_THROW(fem::make_model(p, {}), pm::ModelError);
  p.groups = {box_group("left", {0, 0, 0}, {0, 1, 0})};
  p.dirichlet = {fix("missing", {true, true, true})};
  EXPECT_THROW(fem::make_model(p, {}), pm::ModelError);
  p.dirichlet.clear();
  auto model = fem::make_model(p, {});
  EXPECT_THROW(model->displacement({3, 3, 0}), pm::ModelError);
  p.materials = {fem::Material::isotropic(1e9, 0.6)};
  EXPECT_THROW(fem::make_model(p, {}), pm::ModelError);
  fem::Discretisation d;
  d.degree = 3;
  p.materials = {fem::Material::isotropic(1e9, 0.3)};
  EXPECT_THROW(fem::make_model(p, d), pm::ModelError);
}

// A free-free bar pulled by equal and opposite total forces: the solver pins the three rigid
// modes (the pins carry no force) and the stretch is F L / (E A) as for the held bar.
TEST(FemStatic, FreeBodyUnderBalancedLoadsIsPinned) {
  const double L = 2.0, H = 0.5, E = 2e11, nu = 0.3, F = 1e6;
  fem::Problem p;
  p.dim = 2;
  p.mesh.kind = fem::MeshSpec::Kind::Box;
  p.mesh.lo = {0, 0, 0};
  p.mesh.hi = {L, H, 0};
  p.mesh.cells = {8, 2, 1};
  p.materials = {fem::Material::isotropic(E, nu)};
  p.groups = {box_group("left", {0, 0, 0}, {0, H, 0}), box_group("right", {L, 0, 0}, {L, H, 0})};
  fem::Load right{"right", fem::Load::Kind::TotalForce, {}, [F](double) {
                    return Vector{F, 0, 0};
                  }};
  fem::Load left{"left", fem::Load::Kind::TotalForce, {}, [F](double) { return Vector{-F, 0, 0}; }};
  p.loads = {right, left};
  for (auto solver : {fem::StaticOptions::Solver::Direct, fem::StaticOptions::Solver::Iterative}) {
    auto model = fem::make_model(p, {});
    fem::StaticOptions opt;
    opt.solver = solver;
    const auto stats = model->solve_static(opt);
    EXPECT_EQ(stats.pinned, 3u);
    const double stretch =
        model->displacement({L, 0.2, 0})[0] - model->displacement({0, 0.2, 0})[0];
    EXPECT_NEAR(stretch, F * L / (E * H), 1e-8 * F * L / (E * H)) << stats.solver;
    for (const auto& r : model->reactions())
      EXPECT_NEAR(r.force[0], 0, 1e-6 * F);
  }
}

} // namespace
