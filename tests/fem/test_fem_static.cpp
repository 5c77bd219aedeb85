// Static linear elasticity against closed-form solutions: uniaxial bar (exact for Q1), cubic
// cube against the compliance, Kirsch plate with a hole, Lame thick cylinder; reactions.
#include <gtest/gtest.h>

#include <cmath>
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

} // namespace
