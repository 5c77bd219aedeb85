#include "validation/dynamic_check.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bridge/forward_report.hpp"
#include "open/open_case.hpp"
#include "pm/run/run_plan.hpp"
#include "validation/elastic_test.hpp"

namespace validation {

DynamicCheck dynamic_elastic_check(const bridge::LatticeMaterial& m, double size_r0, double strain,
                                   double ramp_periods, double hold_periods) {
  if (m.lattice != pm::LatticeKind::Hex2D)
    throw std::invalid_argument("dynamic check: hex2d only");
  const auto t0 = std::chrono::steady_clock::now();
  DynamicCheck out;
  out.size_r0 = size_r0;
  out.strain = strain;
  // The static test of the same specimen fixes the geometry (rows, grips, A, L).
  ElasticSpecimen sp;
  sp.material = m;
  sp.width_r0 = sp.height_r0 = size_r0;
  sp.axis = 1;
  sp.strain = strain;
  const ElasticTestResult st = run_elastic_test(sp);
  out.E_static = st.E_eff;
  out.E_bridge = st.E_bridge;
  const double r0 = m.r0, h = std::sqrt(3.0) / 2.0 * r0;
  const double W = st.hi[0] + 0.25 * r0, H = st.hi[1] + 0.25 * h;
  const double L = st.grip_length;
  const double c = std::sqrt(st.E_bridge / m.density);
  out.period = 2.0 * L / c;
  out.ramp_time = ramp_periods * out.period;
  out.end_time = out.ramp_time + hold_periods * out.period;
  const double vmax = 2.0 * strain * L / out.ramp_time; // triangle: area eps L

  std::ostringstream cs;
  cs.precision(17);
  cs << "[run]\nname = \"dynamic_check\"\nend_time = " << out.end_time << "\n"
     << "[lattice]\nkind = \"hex2d\"\nr0 = " << r0 << "\nthickness = " << m.thickness << "\n"
     << "[time_step]\nsafety = 0.5\n"
     << "[[phase]]\nname = \"" << m.bond.phase_a << "\"\ndensity = " << m.density << "\n";
  bridge::write_bond_toml(m, cs);
  cs << "[specimen]\nphase = \"" << m.bond.phase_a << "\"\n"
     << "[specimen.shape]\ntype = \"rectangle\"\nlo = [0.0, 0.0]\nhi = [" << W << ", " << H << "]\n"
     << "[[group]]\nname = \"bottom\"\nregion = { type = \"rectangle\", lo = [" << -r0 << ", "
     << -0.5 * h << "], hi = [" << W + r0 << ", " << 0.5 * h << "] }\n"
     << "[[group]]\nname = \"top\"\nregion = { type = \"rectangle\", lo = [" << -r0 << ", "
     << st.hi[1] - 0.5 * h << "], hi = [" << W + r0 << ", " << st.hi[1] + 0.5 * h << "] }\n"
     << "[[boundary]]\ngroup = \"bottom\"\ntype = \"fixed\"\ncomponents = [\"y\"]\n"
     << "[[boundary]]\ngroup = \"top\"\ntype = \"velocity\"\nvy = { t = [0.0, "
     << 0.5 * out.ramp_time << ", " << out.ramp_time << "], value = [0.0, " << vmax << ", 0.0] }\n";
  out.case_text = cs.str();
  pm::RunPlan plan = pm::open_plan_text(out.case_text, "dynamic_check.toml");
  pm::Simulation& sim = *plan.simulation;
  out.particles = sim.state().particles.size();
  out.dt = sim.model().dt;
  const pm::Group* top = nullptr;
  for (const pm::Group& g : sim.model().groups)
    if (g.name == "top")
      top = &g;
  const double t_avg = out.ramp_time + out.period;
  double sum = 0, sum2 = 0;
  long count = 0;
  for (std::uint64_t k = 0; k < plan.steps; ++k) {
    sim.step();
    if (sim.state().time < t_avg)
      continue;
    double F = 0;
    for (std::uint32_t i : top->particles)
      F -= sim.state().particles.f[1][i]; // the support holds the row against the bonds
    sum += F;
    sum2 += F * F;
    ++count;
  }
  out.steps = plan.steps;
  out.F_mean = sum / double(count);
  out.F_std = std::sqrt(std::max(0.0, sum2 / double(count) - out.F_mean * out.F_mean));
  out.E_dyn = out.F_mean / (st.area * strain);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

} // namespace validation
