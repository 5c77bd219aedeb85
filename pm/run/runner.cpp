#include "runner.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <omp.h>
#include <sstream>

#include "pm/build_info.hpp"
#include "pm/output/run_writer.hpp"
#include "pm/run/probes.hpp"
#include "pm/run/progress.hpp"
#include "pm/stable_time_step.hpp"

namespace pm {
namespace {

std::vector<std::string> series_columns(const std::vector<ResolvedProbe>& probes, int dim) {
  std::vector<std::string> c = {"time",   "step", "kinetic",  "bond",         "contact",
                                "broken", "work", "residual", "broken_bonds", "active_contacts"};
  for (const ResolvedProbe& p : probes)
    for (int d = 0; d < dim; ++d)
      c.push_back(p.name + "_f" + "xyz"[d]);
  return c;
}

// The magnitude the energy balance is judged against [J].
double energy_scale(const EnergyLedger& e) {
  return std::max({std::abs(e.initial), std::abs(e.work), e.kinetic + std::abs(e.bond), 1e-300});
}

std::vector<double> series_row(const Simulation& sim, const EnergyLedger& e,
                               const std::vector<ResolvedProbe>& probes) {
  const State& s = sim.state();
  std::vector<double> row = {s.time,
                             double(s.step),
                             e.kinetic,
                             e.bond,
                             e.contact,
                             e.broken,
                             e.work,
                             e.residual(),
                             double(s.broken_bonds),
                             double(sim.contacts().active_pairs())};
  for (const ResolvedProbe& p : probes) {
    const Vec3 f = probe_force(p, s.particles);
    for (int d = 0; d < s.particles.dim; ++d)
      row.push_back(f[d]);
  }
  return row;
}

// Frame times: the explicit list, or every interval from 0 to end_time inclusive.
std::vector<double> frame_schedule(const CaseFile& cf) {
  if (!cf.output.frame_times.empty())
    return cf.output.frame_times;
  std::vector<double> t;
  const double h = *cf.output.frame_interval;
  for (long k = 0; double(k) * h <= cf.end_time * (1 + 1e-12); ++k)
    t.push_back(double(k) * h);
  return t;
}

} // namespace

int run_case(const CaseFile& cf, const RunOptions& opt, std::ostream& log) {
  if (opt.threads > 0)
    omp_set_num_threads(opt.threads);

  BuiltModel built;
  try {
    built = build_model(cf.model);
  } catch (const std::invalid_argument& e) {
    log << "pmfrag: " << cf.path << ": " << e.what() << "\n";
    return kExitCase;
  }
  Model& model = built.model;
  const double k_contact =
      model.contacts.mode == ContactMode::Off ? 0.0 : model.contacts.law.stiffness;
  const StableStep st = stable_time_step(built.state.slots, model.classes, built.state.particles,
                                         model.motion, cf.time_step.max_compression, k_contact);
  model.dt = cf.time_step.dt ? *cf.time_step.dt : cf.time_step.safety * st.bound;
  if (model.dt > st.bound) {
    log << "pmfrag: " << cf.path << ": [time_step] dt = " << model.dt
        << " s exceeds the stable bound " << st.bound << " s\n";
    return kExitCase;
  }
  const std::uint64_t nsteps = std::uint64_t(std::ceil(cf.end_time / model.dt - 1e-9));

  std::vector<ResolvedProbe> probes;
  try {
    probes = resolve_probes(cf.probes, model, built.state.particles);
  } catch (const std::invalid_argument& e) {
    log << "pmfrag: " << cf.path << ": " << e.what() << "\n";
    return kExitCase;
  }

  Simulation sim(std::move(built.model), std::move(built.state));
  const Particles& p = sim.state().particles;
  std::size_t bonds = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    bonds += sim.state().slots.initial_count[i];
  bonds /= 2;

  log << std::setprecision(4);
  log << "pmfrag " << kPmfragVersion << ": case '" << cf.name << "' (" << cf.path << ")\n"
      << "  lattice " << to_string(cf.model.specimen.lattice) << ", " << p.size() << " particles, "
      << bonds << " bonds, " << sim.model().classes.size() - 1 << " bond classes, kernel "
      << sim.kernel_name() << ", " << omp_get_max_threads() << " threads\n"
      << "  time step dt = " << sim.model().dt << " s; stable bound 2/omega_max = " << st.bound
      << " s (Gershgorin, bonds at " << (1 - st.max_compression) << " r_rest"
      << (k_contact > 0 ? ", contacts included" : "")
      << "); margin bound/dt = " << st.bound / sim.model().dt << "\n"
      << "  " << nsteps << " steps to t = " << cf.end_time << " s\n";
  if (cf.model.specimen.lattice == LatticeKind::Bcc3DNearest)
    log << "  warning: bcc3d_nearest has C11 = C12 (no stiffness against tetragonal shear) and "
           "is mechanically unstable; use bcc3d for real runs (doc/model.md)\n";

  std::error_code ec;
  std::filesystem::create_directories(opt.out_dir, ec);
  if (ec) {
    log << "pmfrag: cannot create output directory '" << opt.out_dir << "': " << ec.message()
        << "\n";
    return kExitIo;
  }
  const std::string h5 = (std::filesystem::path(opt.out_dir) / (cf.name + ".h5")).string();

  std::ostringstream resolved;
  resolved << cf.resolved_toml << "\n\n# Derived at run time\n[resolved]\n"
           << std::setprecision(17) << "dt = " << sim.model().dt << "\nstable_bound = " << st.bound
           << "\nsteps = " << nsteps << "\nparticles = " << p.size() << "\nbonds = " << bonds
           << "\ncontact_stiffness = " << sim.model().contacts.law.stiffness << "\nkernel = \""
           << sim.kernel_name() << "\"\nthreads = " << omp_get_max_threads() << "\n";
  RunMetadata meta;
  meta.case_toml = resolved.str();
  meta.case_path = cf.path;
  meta.build_info = build_info();
  meta.series_columns = series_columns(probes, p.dim);
  meta.overwrite = opt.overwrite;

  int code = kExitOk;
  std::string failure;
  try {
    RunWriter writer(h5, sim, meta);
    const std::vector<double> frames = frame_schedule(cf);
    std::size_t next_frame = 0;
    double next_series = 0.0;
    const double half = 0.5 * sim.model().dt;
    // Writes what is due (a series row also when forced; the current state as a frame also
    // when forced or on a blow-up); returns false if the energy balance shows a blow-up.
    auto output_due = [&](bool force_series, bool force_frame) {
      const double t = sim.state().time;
      bool balanced = true;
      if (t + half >= next_series || force_series) {
        const EnergyLedger e = sim.energy();
        writer.append_series(series_row(sim, e, probes));
        if (std::abs(e.residual()) > 0.5 * energy_scale(e)) {
          std::ostringstream why;
          why << "energy blow-up at t = " << t << " s (step " << sim.state().step
              << "): the balance residual " << e.residual() << " J exceeds half the energy scale "
              << energy_scale(e) << " J";
          if (failure.empty()) // keep the guard's reason when it stopped the run first
            failure = why.str();
          balanced = false;
        }
        if (cf.output.breaks)
          writer.append_break_events(sim.take_break_events());
        else
          sim.take_break_events();
        while (next_series <= t + half)
          next_series += cf.output.series_interval;
      }
      bool frame = false;
      while (next_frame < frames.size() && frames[next_frame] <= t + half) {
        frame = true;
        ++next_frame;
      }
      if (frame || force_frame || !balanced) {
        writer.write_frame(sim);
        writer.flush();
      }
      return balanced;
    };
    Progress progress(log, nsteps, opt.progress);
    output_due(false, false);
    // Series rows and break events also reach the disk at least every 10 s of wall time, so a
    // killed run loses little even when frames are far apart.
    double last_flush = 0.0;
    for (std::uint64_t s = 0; s < nsteps; ++s) {
      sim.step();
      if (sim.state().step % 100 == 0 && progress.elapsed() - last_flush > 10.0) {
        writer.flush();
        last_flush = progress.elapsed();
      }
      if (sim.state().step % 100 == 0 || s + 1 == nsteps) {
        failure = sim.health_check();
        if (!failure.empty()) {
          output_due(true, true); // the last state
          code = kExitUnstable;
          break;
        }
      }
      if (!output_due(s + 1 == nsteps, false)) {
        code = kExitUnstable;
        break;
      }
      progress.update(sim.state().step, sim.state().time, sim.state().broken_bonds);
    }
    progress.finish(sim.state().step, sim.state().time, sim.state().broken_bonds);
    writer.flush();
    const double wall = progress.elapsed();
    const EnergyLedger e = sim.energy();
    const double scale = energy_scale(e);
    log << std::setprecision(4) << (code == kExitOk ? "done" : "STOPPED") << ": "
        << sim.state().step << " steps in " << wall << " s ("
        << double(p.size()) * double(sim.state().step) / std::max(wall, 1e-9)
        << " particle-steps/s)\n"
        << "  broken bonds " << sim.state().broken_bonds << " of " << bonds << "\n"
        << "  energy [J]: kinetic " << e.kinetic << ", bond " << e.bond << ", contact " << e.contact
        << ", broken " << e.broken << ", work in " << e.work << ", balance residual "
        << e.residual() << " (" << e.residual() / scale << " of the energy scale)\n"
        << "  output: " << h5 << " (+ .xmf, _series.csv)\n";
  } catch (const std::runtime_error& e) {
    log << "\npmfrag: output error: " << e.what() << "\n";
    return kExitIo;
  }
  if (code == kExitUnstable)
    log << "pmfrag: run unstable: " << failure << "\n  the last state was written to " << h5
        << "\n";
  return code;
}

} // namespace pm
