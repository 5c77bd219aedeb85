#include "run_plan.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "pm/case/case_problems.hpp"
#include "pm/errors.hpp"
#include "pm/lattice.hpp"

namespace pm {
namespace {

std::string fmt(double v, int precision = 6) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

// Collects problems, each "location: message", and throws them together.
struct Problems {
  const CaseFile& cf;
  CaseProblems lines;
  void add(const std::string& subject, const std::string& message) {
    lines.add(cf.location_of(subject) + ": " + message);
  }
  void add(const ModelError& e) { add(e.subject(), e.what()); }
  void throw_if_any() const { lines.throw_if_any(); }
};

// Frame times: the explicit list, or k * interval for k = 0, 1, ... up to end_time.
std::vector<double> frame_times(const CaseFile& cf, Problems& problems) {
  if (!cf.output.frame_times.empty())
    return cf.output.frame_times;
  const double h = *cf.output.frame_interval;
  const double count = std::floor(cf.end_time / h * (1 + 1e-12)) + 1;
  if (!(count <= double(kMaxFrames))) {
    problems.add("output.frame_interval",
                 "[output] frame_interval = " + fmt(h) + " s asks for " + fmt(count, 3) +
                     " frames up to end_time = " + fmt(cf.end_time) + " s; at most " +
                     std::to_string(kMaxFrames) + " are allowed");
    return {};
  }
  std::vector<double> t;
  for (std::size_t k = 0; k < std::size_t(count); ++k)
    t.push_back(double(k) * h);
  return t;
}

// Particles that lie just outside a group's region (between the selection tolerance and
// 1 % of r0): a region edge placed a hair off a lattice row. Returns "" if there are none.
std::string near_miss(const GroupSpec& g, const Particles& p, double r0) {
  const double tol = 1e-6 * r0, band = 1e-2 * r0;
  std::size_t count = 0;
  std::size_t first = 0;
  double gap = band;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 x = p.position(i);
    if (!g.region->contains(x, band) || g.region->contains(x, tol))
      continue;
    // Distance to the region by bisection on the tolerance.
    double lo = tol, hi = band;
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      (g.region->contains(x, mid) ? hi : lo) = mid;
    }
    if (count == 0 || hi < gap) {
      gap = hi;
      first = i;
    }
    ++count;
  }
  if (count == 0)
    return {};
  const Vec3 x = p.position(first);
  std::ostringstream s;
  s.precision(10);
  s << count << " particle(s) lie just outside its region, the nearest " << std::setprecision(3)
    << gap << " m (" << gap / r0 << " r0) away at (" << std::setprecision(10) << x[0] << ", "
    << x[1];
  if (p.dim == 3)
    s << ", " << x[2];
  s << "): the region's edge is a hair off that lattice row or column (selection tolerance "
    << std::setprecision(3) << tol << " m = 1e-6 r0); move the edge onto it or half a row away";
  return s.str();
}

ModelCounts count_model(const Model& model, const State& state) {
  ModelCounts c;
  const Particles& p = state.particles;
  c.particles = p.size();
  std::vector<std::size_t> per_phase(model.phase_names.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    ++per_phase[p.phase[i]];
  for (std::size_t k = 0; k < per_phase.size(); ++k)
    c.particles_per_phase.emplace_back(model.phase_names[k], per_phase[k]);
  std::map<std::string, std::size_t> per_type;
  for (std::size_t k = 1; k < model.classes.size(); ++k)
    per_type[model.classes.classes[k].type_name] += 0;
  const BondSlots& s = state.slots;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < s.stride; ++k) {
      const std::size_t slot = s.slot(i, k);
      if (s.bond_class[slot] != 0 && s.neighbour[slot] > i) {
        ++per_type[model.classes.classes[s.bond_class[slot]].type_name];
        ++c.bonds;
      }
    }
  c.bonds_per_type.assign(per_type.begin(), per_type.end());
  for (const Group& g : model.groups)
    c.particles_per_group.emplace_back(g.name, g.particles.size());
  return c;
}

} // namespace

std::size_t estimate_state_bytes(const State& state) {
  const Particles& p = state.particles;
  std::size_t b = 0;
  for (int d = 0; d < 3; ++d)
    b += (p.x[d].capacity() + p.v[d].capacity() + p.f[d].capacity()) * sizeof(double);
  b += p.phase.capacity() + p.motion.capacity();
  const BondSlots& s = state.slots;
  b += s.neighbour.capacity() * sizeof(s.neighbour[0]) + s.bond_class.capacity() +
       s.initial_count.capacity();
  return b;
}

namespace {

// An inclusion or void that selects no particle is almost always a mistyped coordinate:
// harmless to the run, so a warning with the key's file:line. Inclusions are checked against
// the particles as built; voids against the lattice sites of the specimen's shape (generated
// again only when the case has voids).
void warn_empty_specimen_parts(const CaseFile& cf, const Particles& p,
                               std::vector<std::string>& warnings) {
  const SpecimenSpec& sp = cf.model.specimen;
  const double tol = 1e-6 * sp.r0;
  auto any_inside = [&](const Region& region, auto&& positions, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i)
      if (region.contains(positions(i), tol))
        return true;
    return false;
  };
  auto particle = [&](std::size_t i) {
    return Vec3{p.x[0][i], p.x[1][i], p.dim == 3 ? p.x[2][i] : 0.0};
  };
  for (std::size_t k = 0; k < sp.inclusions.size(); ++k)
    if (!any_inside(*sp.inclusions[k].region, particle, p.size()))
      warnings.push_back(cf.location_of("specimen.inclusion." + std::to_string(k)) +
                         ": [[specimen.inclusion]] of phase '" + sp.inclusions[k].phase +
                         "' selects no particle (outside the specimen, inside a void or "
                         "thinner than r0)");
  if (sp.voids.empty())
    return;
  // A random network's sites are made outside the voids: the regular lattice of the same
  // dimension and r0 stands in for "would this void remove anything".
  const LatticeKind probe = !is_random_network(sp.lattice) ? sp.lattice
                            : lattice_dim(sp.lattice) == 2 ? LatticeKind::Hex2D
                                                           : LatticeKind::Bcc3D;
  const LatticeSites sites = generate_lattice(probe, sp.r0, *sp.shape);
  for (std::size_t k = 0; k < sp.voids.size(); ++k)
    if (!any_inside(
            *sp.voids[k], [&](std::size_t i) { return sites.position[i]; }, sites.size()))
      warnings.push_back(cf.location_of("specimen.void." + std::to_string(k)) +
                         ": [[specimen.void]] removes no particle (outside the specimen or "
                         "thinner than r0)");
}

} // namespace

RunPlan make_run_plan(const CaseFile& cf) {
  Problems problems{cf, {}};
  BuildOptions options;
  options.allow_empty_groups = true; // reported below, all at once
  BuiltModel built;
  try {
    built = build_model(cf.model, options);
  } catch (const ModelError& e) {
    problems.add(e);
    problems.throw_if_any();
  }
  RunPlan plan;
  plan.source = cf;
  const double r0 = cf.model.specimen.r0;

  // Groups: empty ones are errors, near misses warnings (both name the nearest particle).
  for (std::size_t k = 0; k < built.model.groups.size(); ++k) {
    const GroupSpec& g = cf.model.groups[k];
    // A random network has no rows for a region's edge to be a hair off: no near misses.
    const std::string miss = is_random_network(cf.model.specimen.lattice)
                                 ? std::string()
                                 : near_miss(g, built.state.particles, r0);
    if (built.model.groups[k].particles.empty())
      problems.add("group." + g.name, "[[group]] '" + g.name + "' selects no particle" +
                                          (miss.empty() ? std::string() : "; " + miss));
    else if (!miss.empty())
      plan.warnings.push_back(
          cf.location_of("group." + g.name) + ": group '" + g.name + "' selects " +
          std::to_string(built.model.groups[k].particles.size()) + " particles, but " + miss);
  }

  // Time step and step count.
  try {
    plan.time_step = choose_time_step(built.model, built.state, cf.time_step);
    const double steps = std::ceil(cf.end_time / plan.time_step.dt - 1e-9);
    if (!(steps <= double(kMaxSteps)))
      problems.add("run.end_time", "[run] end_time = " + fmt(cf.end_time) +
                                       " s with dt = " + fmt(plan.time_step.dt) + " s is " +
                                       fmt(steps, 3) + " steps; at most " +
                                       fmt(double(kMaxSteps), 3) + " are allowed");
    else
      plan.steps = std::uint64_t(std::max(steps, 1.0));
  } catch (const ModelError& e) {
    problems.add(e.subject(),
                 (e.subject() == "time_step.dt" ? std::string("[time_step] ") : std::string()) +
                     e.what());
  }

  // Probes.
  try {
    plan.probes = resolve_probes(cf.probes, built.model, built.state.particles);
  } catch (const ModelError& e) {
    problems.add(e);
  }

  // Output schedule.
  plan.schedule.frame_times = frame_times(cf, problems);
  plan.schedule.series_interval = cf.output.series_interval;
  const double rows = std::floor(cf.end_time / cf.output.series_interval) + 1;
  if (!(rows <= double(kMaxSeriesRows)))
    problems.add("output.series_interval",
                 "[output] series_interval = " + fmt(cf.output.series_interval) + " s asks for " +
                     fmt(rows, 3) + " series rows; at most " + fmt(double(kMaxSeriesRows), 3) +
                     " are allowed");
  else
    plan.schedule.series_rows = std::uint64_t(rows);

  problems.throw_if_any();

  built.model.dt = plan.time_step.dt;
  plan.counts = count_model(built.model, built.state);
  const std::size_t n = plan.counts.particles;
  const int dim = built.state.particles.dim;
  plan.bytes_per_frame = n * (3 * std::size_t(dim) * sizeof(double) + sizeof(double));
  // The state, the simulation's work arrays (break flags, constraint forces, contact lists
  // are small against it) and one frame's write buffer.
  plan.memory_bytes = estimate_state_bytes(built.state) + plan.bytes_per_frame;
  warn_empty_specimen_parts(cf, built.state.particles, plan.warnings);
  if (cf.model.specimen.lattice == LatticeKind::Bcc3DNearest)
    plan.warnings.push_back(cf.location_of("lattice") +
                            ": bcc3d_nearest has C11 = C12 (no stiffness against tetragonal "
                            "shear) and is mechanically unstable; use bcc3d for real runs "
                            "(doc/model.md)");
  plan.simulation = std::make_unique<Simulation>(std::move(built.model), std::move(built.state));
  return plan;
}

std::string resolved_case_toml(const RunPlan& plan, int threads) {
  const Simulation& sim = *plan.simulation;
  std::ostringstream s;
  // One [resolved] table: after the [resolved.bonds."NAME"] tables of the bridge (a super-table
  // defined after its sub-tables is valid TOML), so no key here may be called `bonds`.
  s << plan.source.resolved_toml << "\n\n# Derived at run time\n[resolved]\n"
    << std::setprecision(17) << "dt = " << sim.model().dt
    << "\nstable_bound = " << plan.time_step.stable.bound << "\nsteps = " << plan.steps
    << "\nparticles = " << plan.counts.particles << "\nintact_bonds = " << plan.counts.bonds
    << "\ncontact_stiffness = " << sim.model().contacts.law.stiffness << "\nkernel = \""
    << sim.kernel_name() << "\"\nthreads = " << threads << "\n";
  return s.str();
}

} // namespace pm
