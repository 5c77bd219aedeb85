#include "validation/wave_validation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "bridge/cauchy_born.hpp"
#include "bridge/lattice_material.hpp"
#include "bridge/wave_speeds.hpp"
#include "fem_reference/case_adapter.hpp"
#include "fem_reference/elastic_model.hpp"
#include "pm/errors.hpp"
#include "pm/run/probes.hpp"
#include "pm/run/run_plan.hpp"
#include "pm/run/threads.hpp"

namespace validation {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string fmt(double v, int digits = 4) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

// A model error pointing at the case item responsible ("file:line:col: message").
pm::ModelError case_fault(const pm::CaseFile& cf, const std::string& subject,
                          const std::string& msg) {
  return pm::ModelError(cf.location_of(subject) + ": validate waves: " + msg, subject);
}

// The phase's lattice material: its own bond type, as the FEM adapter reads it.
bridge::LatticeMaterial phase_material(const pm::CaseFile& cf) {
  const auto& spec = cf.model.specimen;
  if (spec.lattice != pm::LatticeKind::Hex2D)
    throw case_fault(cf, "lattice", "the lattice must be hex2d");
  if (!spec.inclusions.empty() || !spec.voids.empty())
    throw case_fault(cf, "specimen",
                     "the specimen must be one phase without voids (the "
                     "analytic speeds are one material's)");
  const auto ph = std::find_if(cf.model.phases.begin(), cf.model.phases.end(),
                               [&](const pm::PhaseSpec& p) { return p.name == spec.base_phase; });
  const auto bt = std::find_if(
      cf.model.bond_types.begin(), cf.model.bond_types.end(), [&](const pm::BondTypeSpec& b) {
        return b.phase_a == spec.base_phase && b.phase_b == spec.base_phase;
      });
  if (ph == cf.model.phases.end() || bt == cf.model.bond_types.end())
    throw case_fault(cf, "specimen", "phase '" + spec.base_phase + "' has no bond type of its own");
  bridge::LatticeMaterial lm;
  lm.lattice = spec.lattice;
  lm.r0 = spec.r0;
  lm.thickness = spec.thickness;
  lm.density = ph->density;
  lm.bond = *bt;
  return lm;
}

bool is_zero(const pm::TimeFunction& f) {
  return f.is_constant() && f(0) == 0;
}

// The face the pulse group lies on: thin along one axis and on that side of the specimen.
LoadedFace find_face(const pm::CaseFile& cf, const pm::Particles& p, const pm::Group& g,
                     const std::string& subject) {
  const pm::Bounds b = cf.model.specimen.shape->bounds();
  const double r0 = cf.model.specimen.r0;
  double glo[2] = {1e300, 1e300}, ghi[2] = {-1e300, -1e300};
  for (std::uint32_t i : g.particles)
    for (int d = 0; d < 2; ++d)
      glo[d] = std::min(glo[d], p.x[d][i]), ghi[d] = std::max(ghi[d], p.x[d][i]);
  LoadedFace f;
  f.lo[0] = b.lo[0], f.lo[1] = b.lo[1], f.hi[0] = b.hi[0], f.hi[1] = b.hi[1];
  int found = 0;
  for (int a = 0; a < 2; ++a) {
    if (ghi[a] - glo[a] > 0.75 * r0)
      continue;
    if (glo[a] - b.lo[a] < 0.75 * r0)
      f.axis = a, f.side = -1, ++found;
    else if (b.hi[a] - ghi[a] < 0.75 * r0)
      f.axis = a, f.side = +1, ++found;
  }
  if (found != 1)
    throw case_fault(cf, subject,
                     "the pulse group '" + g.name +
                         "' must be one particle layer on one face of the specimen");
  return f;
}

// Samples a velocity history on [0, t_end] and its support (where it is not zero).
struct Loading {
  std::vector<double> t, v;
  double t0 = 0, t1 = 0;
  bool nonzero = false;
};
Loading sample_loading(const std::function<double(double)>& v, double t_end) {
  Loading l;
  const int n = 20000;
  double vmax = 0;
  for (int i = 0; i <= n; ++i) {
    l.t.push_back(t_end * i / n);
    l.v.push_back(v(l.t.back()));
    vmax = std::max(vmax, std::abs(l.v.back()));
  }
  if (vmax == 0)
    return l;
  l.nonzero = true;
  std::size_t first = l.v.size(), last = 0;
  for (std::size_t i = 0; i < l.v.size(); ++i)
    if (std::abs(l.v[i]) > 1e-9 * vmax)
      last = i, first = std::min(first, i);
  l.t0 = l.t[first ? first - 1 : 0];
  l.t1 = l.t[std::min(last + 1, l.t.size() - 1)];
  return l;
}

void write_csv(const std::string& path, const std::vector<std::string>& header,
               const std::vector<std::vector<double>>& columns) {
  std::ofstream f(path);
  for (std::size_t c = 0; c < header.size(); ++c)
    f << (c ? "," : "") << header[c];
  f << "\n" << std::setprecision(10);
  const std::size_t rows = columns.empty() ? 0 : columns[0].size();
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c)
      f << (c ? "," : "") << columns[c][r];
    f << "\n";
  }
  if (!f)
    throw pm::OutputError("validate waves: cannot write " + path);
}

WaveArrival arrival_of(const std::vector<double>& t, const std::vector<double>& s, double fraction,
                       double t_end, double t_ref, double depth) {
  WaveArrival w;
  w.arrival = detect_arrival(t, s, fraction, t_end);
  if (w.arrival.found && w.arrival.time > t_ref)
    w.speed = depth / (w.arrival.time - t_ref);
  return w;
}

// Fitted speed over the probes whose arrival of this wave in this model is resolved.
double fit_over(const std::vector<ProbeHistory>& probes, WaveArrival ProbeHistory::*m) {
  std::vector<double> d, t;
  for (const ProbeHistory& p : probes)
    if ((p.*m).arrival.resolved)
      d.push_back(p.depth), t.push_back((p.*m).arrival.time);
  return fit_speed(d, t);
}

} // namespace

WaveResult run_wave_validation(const pm::CaseFile& cf, const WaveOptions& opt, std::ostream& log) {
  WaveResult res;
  const bridge::LatticeMaterial lm = phase_material(cf);
  const double r0 = lm.r0;
  if (opt.threads > 0) {
    pm::set_thread_count(opt.threads);
    fem::set_thread_limit(static_cast<unsigned>(opt.threads));
  }

  // ---- the engine's plan: particles, the pulse boundary, the probe particles
  pm::RunPlan plan = pm::make_run_plan(cf);
  pm::Simulation& sim = *plan.simulation;
  const pm::Model& model = sim.model();
  const pm::Particles& P = sim.state().particles;
  const pm::VelocityConstraint* pulse = nullptr;
  for (const auto& c : model.constraints)
    if (!is_zero(c.velocity[0]) || !is_zero(c.velocity[1])) {
      if (pulse)
        throw case_fault(cf, "boundary." + c.name,
                         "exactly one [[boundary]] may prescribe a non-zero velocity (the pulse); "
                         "found '" +
                             pulse->name + "' and '" + c.name + "'");
      pulse = &c;
    }
  if (!pulse)
    throw case_fault(cf, "", "no [[boundary]] prescribes a velocity pulse");
  const std::string pulse_subject = "boundary." + pulse->name;
  if ((pulse->mask & 3) != 3)
    throw case_fault(cf, pulse_subject,
                     "the pulse boundary must prescribe both in-plane components "
                     "(the face moves as given, in PM and FEM alike)");
  res.face = find_face(cf, P, model.groups[pulse->group], pulse_subject);
  const int ax = res.face.axis, tx = 1 - ax;
  const double inward = -res.face.side; // +1 for the lo face
  // P: the velocity along the inward normal; S: along the face (+ the other axis).
  const pm::TimeFunction vn = pulse->velocity[ax], vt = pulse->velocity[tx];
  auto load_L = [&](double t) { return inward * vn(t); };
  auto load_T = [&](double t) { return vt(t); };
  const Loading LL = sample_loading(load_L, cf.end_time), LT = sample_loading(load_T, cf.end_time);
  res.has_P = LL.nonzero, res.has_S = LT.nonzero;
  for (const Loading* l : {&LL, &LT})
    if (l->nonzero &&
        std::abs(l->v.back()) >
            1e-6 * std::abs(*std::max_element(l->v.begin(), l->v.end(), [](double a, double b) {
              return std::abs(a) < std::abs(b);
            })))
      throw case_fault(cf, pulse_subject,
                       "the pulse velocity must return to zero before [run] "
                       "end_time (a pulse, not a step)");
  if (!res.has_P && !res.has_S)
    throw case_fault(cf, pulse_subject, "the pulse velocity is zero at every time");
  if (LL.nonzero)
    res.t_ref_L = detect_arrival(LL.t, LL.v, opt.fraction, cf.end_time).time;
  if (LT.nonzero)
    res.t_ref_T = detect_arrival(LT.t, LT.v, opt.fraction, cf.end_time).time;

  // ---- analytic speeds: the Christoffel speeds of the phase's Cauchy-Born stiffness
  const Eigen::MatrixXd C = bridge::elastic_stiffness(lm);
  Eigen::Vector3d n(0, 0, 0);
  n[ax] = inward;
  const bridge::WaveSpeeds ws = bridge::wave_speeds(C, lm.density, n);
  res.c_L = ws.longitudinal, res.c_T = ws.transverse_fast;

  std::vector<pm::ProbeSpec> point_specs;
  for (const auto& s : cf.probes)
    if (s.kind == pm::ProbeSpec::Kind::Point)
      point_specs.push_back(s);
  if (point_specs.empty())
    throw case_fault(cf, "", "the case needs point [[probe]]s along the path");
  const auto resolved = pm::resolve_probes(point_specs, model, P);
  for (std::size_t k = 0; k < point_specs.size(); ++k) {
    ProbeHistory h;
    h.name = point_specs[k].name;
    h.point[0] = point_specs[k].at[0], h.point[1] = point_specs[k].at[1];
    h.particle = resolved[k].particles.at(0);
    h.particle_offset =
        std::hypot(P.x[0][h.particle] - h.point[0], P.x[1][h.particle] - h.point[1]);
    h.depth = res.face.depth(h.point);
    h.window_end = reflection_window(res.face, h.point, res.c_L);
    res.probes.push_back(std::move(h));
  }
  res.particles = plan.counts.particles;
  res.bonds = plan.counts.bonds;
  res.pm_dt = model.dt;
  res.pm_steps = plan.steps;

  // ---- the engine: step and sample the probe particles' velocities
  const double interval = cf.output.series_interval > 0 ? cf.output.series_interval : model.dt;
  log << "validate waves: PM " << res.particles << " particles, " << res.bonds << " bonds, "
      << plan.steps << " steps of " << fmt(model.dt) << " s\n";
  auto t0 = Clock::now();
  auto sample_pm = [&] {
    res.time.push_back(sim.state().time);
    for (ProbeHistory& h : res.probes) {
      h.pm_L.push_back(inward * P.v[ax][h.particle]);
      h.pm_T.push_back(P.v[tx][h.particle]);
    }
  };
  sample_pm();
  std::uint64_t next = 1;
  for (std::uint64_t s = 0; s < plan.steps; ++s) {
    sim.step();
    if (sim.state().time >= static_cast<double>(next) * interval - model.dt / 2) {
      sample_pm();
      next = static_cast<std::uint64_t>(std::floor(sim.state().time / interval + 0.5)) + 1;
    }
  }
  const std::string health = sim.health_check();
  if (!health.empty())
    throw pm::InstabilityError("validate waves: PM run unstable: " + health);
  res.pm_wall_s = seconds_since(t0);

  // ---- the FEM with the same loading (case adapter: the boundary as u(t) = int v)
  t0 = Clock::now();
  fem::CaseOptions copt;
  copt.mesh_size = opt.fem_mesh_size > 0 ? opt.fem_mesh_size : r0;
  fem::CaseProblem cp = fem::case_problem(cf, copt);
  fem::Discretisation disc;
  disc.degree = opt.fem_degree;
  auto fm = fem::make_model(cp.problem, disc);
  res.fem_dofs = fm->mesh_stats().dofs;
  res.fem_cells = fm->mesh_stats().cells;
  fem::DynamicOptions dopt;
  dopt.end_time = cf.end_time;
  dopt.sample_interval = interval;
  for (const ProbeHistory& h : res.probes)
    dopt.probes.push_back({h.point[0], h.point[1], 0});
  log << "validate waves: FEM Q" << disc.degree << ", " << res.fem_cells << " cells, "
      << res.fem_dofs << " DoFs, h = " << fmt(copt.mesh_size) << " m\n";
  const fem::DynamicResult dr = fm->run_dynamic(dopt);
  res.fem_steps = dr.steps;
  res.fem_dt = dr.dt;
  res.fem_wall_s = seconds_since(t0);
  for (std::size_t k = 0; k < res.probes.size(); ++k) {
    std::vector<double> L, T;
    for (const auto& row : dr.probes) {
      L.push_back(inward * row[k].v[ax]);
      T.push_back(row[k].v[tx]);
    }
    res.probes[k].fem_L = interpolate(dr.time, L, res.time);
    res.probes[k].fem_T = interpolate(dr.time, T, res.time);
  }

  // ---- arrivals, speeds, L2 in the reflection-free window
  for (ProbeHistory& h : res.probes) {
    const double te = h.window_end;
    if (res.has_P) {
      h.pm_P = arrival_of(res.time, h.pm_L, opt.fraction, te, res.t_ref_L, h.depth);
      h.fem_P = arrival_of(res.time, h.fem_L, opt.fraction, te, res.t_ref_L, h.depth);
      h.l2_L = relative_l2(res.time, h.pm_L, h.fem_L, te);
    }
    if (res.has_S) {
      h.pm_S = arrival_of(res.time, h.pm_T, opt.fraction, te, res.t_ref_T, h.depth);
      h.fem_S = arrival_of(res.time, h.fem_T, opt.fraction, te, res.t_ref_T, h.depth);
      h.l2_T_valid = h.fem_S.arrival.resolved;
      if (h.l2_T_valid)
        h.l2_T = relative_l2(res.time, h.pm_T, h.fem_T, te);
    }
  }
  res.pm_fit_L = fit_over(res.probes, &ProbeHistory::pm_P);
  res.fem_fit_L = fit_over(res.probes, &ProbeHistory::fem_P);
  res.pm_fit_T = fit_over(res.probes, &ProbeHistory::pm_S);
  res.fem_fit_T = fit_over(res.probes, &ProbeHistory::fem_S);

  // ---- the lattice's dispersion along the pulse direction and the pulse's spectrum
  DispersionSummary& ds = res.dispersion;
  const auto shells = bridge::resolve_shells(lm);
  const pm::PowerLaw& law = shells.at(0).law;
  ds.springs.k = (law.q - law.p) * law.G / std::pow(shells[0].rest_length, law.p + 1);
  ds.springs.mass = bridge::particle_mass(lm);
  ds.springs.r0 = r0;
  ds.angle = ax == 0 ? 0.0 : std::numbers::pi / 2;
  ds.lambda_1pct_L = wavelength_within(ds.springs, ds.angle, true, 0.01);
  ds.lambda_1pct_T = wavelength_within(ds.springs, ds.angle, false, 0.01);
  if (res.has_P) {
    ds.spectrum_L = pulse_spectrum(load_L, LL.t0, LL.t1);
    ds.lambda99_L = res.c_L / ds.spectrum_L.f99;
    ds.lambda50_L = res.c_L / ds.spectrum_L.f50;
  }
  if (res.has_S) {
    ds.spectrum_T = pulse_spectrum(load_T, LT.t0, LT.t1);
    ds.lambda99_T = res.c_T / ds.spectrum_T.f99;
    ds.lambda50_T = res.c_T / ds.spectrum_T.f50;
  }
  for (int i = 0; i <= 80; ++i) // 2 r0 .. 200 r0, log spaced
    ds.table.push_back(hex_speed_ratio(ds.springs, ds.angle, r0 * 2 * std::pow(100.0, i / 80.0)));
  const double cl_springs = hex_long_wave_cL(ds.springs), ct_springs = hex_long_wave_cT(ds.springs);

  // ---- the record
  ReportRecord& rec = res.record;
  rec.kind = "wave_validation";
  rec.title = "Wave validation: " + cf.name + " (PM vs FEM, pulse along " +
              std::string(ax == 0 ? "x" : "y") + ")";
  rec.input_file = cf.path;
  rec.input_text = cf.resolved_toml;
  const std::string det = "detector: first crossing of " + fmt(opt.fraction, 3) +
                          " x the pulse peak, minus the same on the loading history";
  auto add_speed = [&](const std::string& what, double v, double ref) {
    if (v > 0)
      rec.checks.push_back(relative_check(what, v, ref, "m/s", opt.speed_tolerance, det));
  };
  add_speed("c_L PM (fit over probes)", res.pm_fit_L, res.c_L);
  add_speed("c_L FEM (fit over probes)", res.fem_fit_L, res.c_L);
  add_speed("c_T PM (fit over probes)", res.pm_fit_T, res.c_T);
  add_speed("c_T FEM (fit over probes)", res.fem_fit_T, res.c_T);
  for (const ProbeHistory& h : res.probes) {
    const std::string at = " at " + h.name + " (" + fmt(h.depth / r0) + " r0)";
    if (h.pm_P.arrival.resolved)
      add_speed("P speed PM" + at, h.pm_P.speed, res.c_L);
    if (h.fem_P.arrival.resolved)
      add_speed("P speed FEM" + at, h.fem_P.speed, res.c_L);
    if (h.pm_S.arrival.resolved)
      add_speed("S speed PM" + at, h.pm_S.speed, res.c_T);
    if (h.fem_S.arrival.resolved)
      add_speed("S speed FEM" + at, h.fem_S.speed, res.c_T);
    const std::string wnote = "relative L2 of PM - FEM over t <= " + fmt(h.window_end) +
                              " s (first reflection, from the geometry and c_L)";
    if (res.has_P) {
      Check c{"L2(PM - FEM)/|FEM| v_normal" + at, h.l2_L, 0, "-", h.l2_L, opt.l2_tolerance,
              h.l2_L <= opt.l2_tolerance,         wnote};
      rec.checks.push_back(c);
    }
    if (h.l2_T_valid) {
      Check c{"L2(PM - FEM)/|FEM| v_tangential" + at,
              h.l2_T,
              0,
              "-",
              h.l2_T,
              opt.l2_tolerance,
              h.l2_T <= opt.l2_tolerance,
              wnote};
      rec.checks.push_back(c);
    }
  }
  rec.checks.push_back(relative_check("c_L of the springs (dynamical matrix, q -> 0) vs bridge",
                                      cl_springs, res.c_L, "m/s", 1e-9));
  rec.checks.push_back(relative_check("c_T of the springs (dynamical matrix, q -> 0) vs bridge",
                                      ct_springs, res.c_T, "m/s", 1e-9));
  rec.notes.push_back("Analytic speeds (bridge::wave_speeds of the Cauchy-Born stiffness): c_L = " +
                      fmt(res.c_L, 6) + " m/s, c_T = " + fmt(res.c_T, 6) + " m/s. " + det +
                      ": t_ref(P) = " + fmt(res.t_ref_L) + " s, t_ref(S) = " + fmt(res.t_ref_T) +
                      " s.");
  rec.notes.push_back("PM: " + std::to_string(res.particles) +
                      " particles, dt = " + fmt(res.pm_dt) + " s, " + std::to_string(res.pm_steps) +
                      " steps, " + fmt(res.pm_wall_s, 3) + " s wall. FEM: Q" +
                      std::to_string(opt.fem_degree) + ", " + std::to_string(res.fem_cells) +
                      " cells, " + std::to_string(res.fem_dofs) + " DoFs, dt = " + fmt(res.fem_dt) +
                      " s, " + std::to_string(res.fem_steps) + " steps, " + fmt(res.fem_wall_s, 3) +
                      " s wall (mesh and set-up included).");
  std::ostringstream disp;
  disp << "Lattice dispersion along the pulse ("
       << (ax == 0 ? "x, along the rows" : "y, across the rows")
       << "): hex2d dynamical matrix with nearest springs k = " << fmt(ds.springs.k)
       << " N/m, m = " << fmt(ds.springs.mass)
       << " kg. Phase speeds are within 1 % of the continuum for "
       << "wavelengths above " << fmt(ds.lambda_1pct_L / r0, 3) << " r0 (P) and "
       << fmt(ds.lambda_1pct_T / r0, 3) << " r0 (S); shorter waves are slower (zone edge at "
       << (ax == 0 ? "2 r0" : "sqrt(3) r0") << "). The other lattice axis ("
       << (ax == 0 ? "y, across the rows" : "x, along the rows") << "): "
       << fmt(wavelength_within(ds.springs, std::numbers::pi / 2 - ds.angle, true, 0.01) / r0, 3)
       << " r0 (P), "
       << fmt(wavelength_within(ds.springs, std::numbers::pi / 2 - ds.angle, false, 0.01) / r0, 3)
       << " r0 (S). A wave of 5 r0 across the rows runs "
       << fmt(100 * (1 - hex_speed_ratio(ds.springs, std::numbers::pi / 2, 5 * r0).longitudinal), 3)
       << " % slow (the engine's measured phase speed there agrees to 0.1 %: "
          "tests/validation/test_waves.cpp).";
  rec.limits.push_back(disp.str());
  std::ostringstream spec;
  spec << "The pulse's spectrum: 99 % of its energy lies at wavelengths above ";
  if (res.has_P)
    spec << fmt(ds.lambda99_L / r0, 3) << " r0 (P; median " << fmt(ds.lambda50_L / r0, 3) << " r0)";
  if (res.has_P && res.has_S)
    spec << " and ";
  if (res.has_S)
    spec << fmt(ds.lambda99_T / r0, 3) << " r0 (S; median " << fmt(ds.lambda50_T / r0, 3) << " r0)";
  const bool in_range = (!res.has_P || ds.lambda99_L >= ds.lambda_1pct_L) &&
                        (!res.has_S || ds.lambda99_T >= ds.lambda_1pct_T);
  spec << (in_range ? ": the pulse is in the lattice's non-dispersive (1 %) range."
                    : ": part of the pulse is shorter than the 1 % wavelength, so its fastest "
                      "wiggles lag (dispersion) and the PM-FEM difference grows with distance.");
  rec.notes.push_back(spec.str());
  rec.notes.push_back("Probes: the case's point probes; the PM sensor is the particle nearest to "
                      "each point at t = 0 (its velocity each sample), the FEM samples the point.");

  // ---- files
  if (!opt.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(opt.out_dir, ec);
    if (ec)
      throw pm::OutputError("validate waves: cannot create '" + opt.out_dir + "': " + ec.message());
    auto path = [&](const std::string& f) {
      return (std::filesystem::path(opt.out_dir) / f).string();
    };
    for (const ProbeHistory& h : res.probes) {
      struct Part {
        const char* tag;
        bool on;
        const std::vector<double>& pm;
        const std::vector<double>& fem;
        const char* label;
      };
      for (const Part& part : {Part{"L", res.has_P, h.pm_L, h.fem_L, "normal"},
                               Part{"T", res.has_S, h.pm_T, h.fem_T, "tangential"}}) {
        if (!part.on)
          continue;
        const std::string file = "waves_" + h.name + "_" + part.tag + ".csv";
        write_csv(path(file), {"t", "pm", "fem"}, {res.time, part.pm, part.fem});
        Series s;
        s.name = "waves_" + h.name + "_" + part.tag;
        s.title = h.name + " (" + fmt(h.depth / r0) + " r0): velocity " + part.label +
                  " to the face; window ends " + fmt(h.window_end) + " s";
        s.file = file;
        s.x = "t";
        s.y = {"pm", "fem"};
        s.xlabel = "t [s]";
        s.ylabel = std::string("v_") + part.label + " [m/s]";
        s.group = "waves";
        rec.series.push_back(s);
      }
    }
    std::vector<std::vector<double>> cols(13);
    for (const ProbeHistory& h : res.probes) {
      const double vals[13] = {h.depth,
                               h.depth / r0,
                               h.window_end,
                               res.t_ref_L + h.depth / res.c_L,
                               h.pm_P.arrival.time,
                               h.fem_P.arrival.time,
                               res.t_ref_T + h.depth / res.c_T,
                               h.pm_S.arrival.time,
                               h.fem_S.arrival.time,
                               h.pm_P.speed / res.c_L - 1,
                               h.fem_P.speed / res.c_L - 1,
                               h.pm_S.arrival.resolved ? h.pm_S.speed / res.c_T - 1 : 0,
                               h.fem_S.arrival.resolved ? h.fem_S.speed / res.c_T - 1 : 0};
      for (int c = 0; c < 13; ++c)
        cols[c].push_back(vals[c]);
    }
    write_csv(path("arrivals.csv"),
              {"depth_m", "depth_r0", "window_end_s", "t_P_analytic", "t_P_pm", "t_P_fem",
               "t_S_analytic", "t_S_pm", "t_S_fem", "err_c_P_pm", "err_c_P_fem", "err_c_S_pm",
               "err_c_S_fem"},
              cols);
    rec.series.push_back(
        Series{"arrivals",
               "Arrival times against depth (analytic: t_ref + d/c)",
               "arrivals.csv",
               "depth_r0",
               {"t_P_analytic", "t_P_pm", "t_P_fem", "t_S_analytic", "t_S_pm", "t_S_fem"},
               "depth from the loaded face [r0]",
               "arrival [s]",
               false,
               false,
               "waves"});
    std::vector<double> wl, rl, rt;
    for (const SpeedRatio& s : ds.table)
      wl.push_back(s.wavelength / r0), rl.push_back(s.longitudinal), rt.push_back(s.transverse);
    write_csv(path("dispersion.csv"), {"wavelength_r0", "c_L_lattice/c_L", "c_T_lattice/c_T"},
              {wl, rl, rt});
    rec.series.push_back(Series{"dispersion",
                                "Lattice phase speed over the continuum speed",
                                "dispersion.csv",
                                "wavelength_r0",
                                {"c_L_lattice/c_L", "c_T_lattice/c_T"},
                                "wavelength [r0]",
                                "c(lambda)/c",
                                true,
                                false,
                                "waves"});
    write_summary(opt.out_dir, rec);
  }
  return res;
}

} // namespace validation
