// Speed of the fem_reference solver: the static problem (set-up, assembly, AMG set-up, CG
// solve) on a refined 2-D and a 3-D box mesh with 1 and 2 threads, and the explicit
// elastodynamic loop in DoF-updates per second.
//
// Problem: a box [0, 1]^dim of E = 70 GPa, nu = 0.3 (2-D plane stress, t = 1 m), fixed at
// x = 0, pulled by a traction of 1 MPa at x = 1; Q1 (--degree 2 for Q2).
// Usage: bench_fem [--dofs2d N] [--dofs3d N] [--threads 1,2] [--reps R] [--degree P]
//                  [--dyn-steps S] [--amg-threshold X]
// Prints one "RESULT key=value ..." line per (case, threads, repetition) and the medians.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "fem_reference/elastic_model.hpp"

namespace {

struct Sample {
  double setup = 0, assembly = 0, amg = 0, solve = 0, total = 0;
  unsigned iterations = 0;
  std::size_t dofs = 0;
};

fem::Problem box_problem(int dim, unsigned n) {
  fem::Problem p;
  p.dim = dim;
  p.mesh.kind = fem::MeshSpec::Kind::Box;
  p.mesh.lo = {0, 0, 0};
  p.mesh.hi = {1, 1, 1};
  p.mesh.cells = {n, n, dim == 3 ? n : 1};
  p.materials = {fem::Material::isotropic(70e9, 0.3, 2700)};
  auto plane = [](int axis, double value) {
    return
        [axis, value](const fem::Point& x, double tol) { return std::abs(x[axis] - value) <= tol; };
  };
  p.groups = {{"x0", plane(0, 0.0)}, {"x1", plane(0, 1.0)}};
  p.dirichlet = {{"x0", {true, true, true}, [](const fem::Point&, double) {
                    return fem::Vector{0, 0, 0};
                  }}};
  fem::Load load;
  load.group = "x1";
  load.traction = [](const fem::Point&, const fem::Vector&, double) {
    return fem::Vector{1e6, 0, 0};
  };
  p.loads = {load};
  return p;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double g_amg_threshold = 0.0; // --amg-threshold

Sample static_run(int dim, unsigned n, unsigned degree) {
  fem::Discretisation d;
  d.degree = degree;
  const auto t0 = std::chrono::steady_clock::now();
  auto model = fem::make_model(box_problem(dim, n), d);
  Sample s;
  s.setup = seconds(t0);
  fem::StaticOptions opt;
  opt.solver = fem::StaticOptions::Solver::Iterative;
  opt.relative_tolerance = 1e-8;
  opt.amg_threshold = g_amg_threshold;
  const auto st = model->solve_static(opt);
  s.total = seconds(t0);
  s.setup += st.setup_s;
  s.assembly = st.assembly_s;
  s.amg = st.preconditioner_s;
  s.solve = st.solve_s;
  s.iterations = st.iterations;
  s.dofs = model->mesh_stats().dofs;
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const auto n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<unsigned> parse_list(const std::string& s) {
  std::vector<unsigned> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    out.push_back(static_cast<unsigned>(std::stoul(item)));
  return out;
}

} // namespace

int main(int argc, char** argv) {
  double dofs2d = 1e6, dofs3d = 1e6;
  unsigned reps = 3, degree = 1, dyn_steps = 200;
  std::vector<unsigned> threads{1, 2};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--dofs2d")
      dofs2d = std::stod(v);
    else if (a == "--dofs3d")
      dofs3d = std::stod(v);
    else if (a == "--threads")
      threads = parse_list(v);
    else if (a == "--reps")
      reps = static_cast<unsigned>(std::stoul(v));
    else if (a == "--degree")
      degree = static_cast<unsigned>(std::stoul(v));
    else if (a == "--amg-threshold")
      g_amg_threshold = std::stod(v);
    else if (a == "--dyn-steps")
      dyn_steps = static_cast<unsigned>(std::stoul(v));
    else {
      std::fprintf(stderr, "bench_fem: unknown option %s\n", a.c_str());
      return 1;
    }
  }
  // Cells per axis for the target DoF count: dim (p n + 1)^dim DoFs.
  auto cells_for = [degree](double dofs, int dim) {
    const double per_axis = std::pow(dofs / dim, 1.0 / dim);
    return dofs > 0 ? static_cast<unsigned>(std::max(1.0, std::round((per_axis - 1) / degree)))
                    : 0u;
  };
  const unsigned n2 = cells_for(dofs2d, 2), n3 = cells_for(dofs3d, 3);
  std::printf("%-6s %-7s %9s %8s %8s %8s %8s %8s %5s\n", "case", "threads", "DoFs", "setup",
              "assemble", "AMG", "CG", "total", "iter");
  for (int dim : {2, 3}) {
    const unsigned n = dim == 2 ? n2 : n3;
    if (n == 0)
      continue;
    for (unsigned t : threads) {
      fem::set_thread_limit(t);
      std::vector<double> setup, assembly, amg, solve, total;
      Sample s;
      for (unsigned r = 0; r < reps; ++r) {
        s = static_run(dim, n, degree);
        setup.push_back(s.setup);
        assembly.push_back(s.assembly);
        amg.push_back(s.amg);
        solve.push_back(s.solve);
        total.push_back(s.total);
        std::printf("RESULT case=static%dd threads=%u rep=%u dofs=%zu setup=%.3f assembly=%.3f "
                    "amg=%.3f cg=%.3f total=%.3f iterations=%u\n",
                    dim, t, r, s.dofs, s.setup, s.assembly, s.amg, s.solve, s.total, s.iterations);
      }
      std::printf("%dd-Q%u  %-7u %9zu %8.2f %8.2f %8.2f %8.2f %8.2f %5u   (medians of %u)\n", dim,
                  degree, t, s.dofs, median(setup), median(assembly), median(amg), median(solve),
                  median(total), s.iterations, reps);
    }
  }
  // Elastodynamics: the 2-D mesh, a fixed number of steps (dt from the power iteration).
  for (unsigned t : threads) {
    if (n2 == 0)
      break;
    fem::set_thread_limit(t);
    std::vector<double> rate;
    for (unsigned r = 0; r < reps; ++r) {
      fem::Discretisation d;
      d.degree = degree;
      auto model = fem::make_model(box_problem(2, n2), d);
      fem::DynamicOptions opt;
      opt.end_time = 1.0; // replaced below by dyn_steps x dt
      opt.sample_interval = 1e30;
      // Estimate dt once with a tiny run, then run dyn_steps steps.
      fem::DynamicOptions probe = opt;
      probe.end_time = 1e-12;
      probe.power_iterations = 50;
      const auto first = model->run_dynamic(probe);
      opt.end_time = dyn_steps * 0.9 * first.dt_bound;
      opt.power_iterations = 50;
      const auto res = model->run_dynamic(opt);
      rate.push_back(res.dof_updates_per_s);
      std::printf("RESULT case=dynamic2d threads=%u rep=%u dofs=%zu steps=%lu loop=%.3f "
                  "dof_updates_per_s=%.4g\n",
                  t, r, model->mesh_stats().dofs, res.steps, res.wall_s, res.dof_updates_per_s);
    }
    std::printf("dynamic 2d-Q%u threads %u: %.1f M DoF-updates/s (median of %u)\n", degree, t,
                median(rate) / 1e6, reps);
  }
  return 0;
}
