#include "runner.hpp"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <omp.h>
#include <sstream>

#include <toml++/toml.h>

#include "pm/bond_forces.hpp"
#include "pm/build_info.hpp"
#include "pm/output/checkpoint_file.hpp"
#include "pm/run/progress.hpp"
#include "pm/run/scheduled_output.hpp"
#include "pm/run/stop_request.hpp"
#include "pm/run/thread_tuner.hpp"

namespace pm {
namespace {

// A TOML string of any text (quotes, backslashes escaped), so the stored case stays TOML.
std::string toml_string(const std::string& text) {
  std::ostringstream s;
  s << toml::value<std::string>(text);
  return s.str();
}

std::string megabytes(std::size_t bytes) {
  std::ostringstream s;
  s << std::setprecision(3) << double(bytes) / 1e6 << " MB";
  return s.str();
}

void print_summary(const RunPlan& plan, const RunSummary& r, std::ostream& log) {
  const EnergyLedger& e = r.energy;
  log << std::setprecision(4) << "  " << r.steps << " steps in " << r.wall_seconds << " s ("
      << double(plan.counts.particles) * double(r.steps) / std::max(r.wall_seconds, 1e-9)
      << " particle-steps/s)\n"
      << "  broken bonds " << plan.simulation->state().broken_bonds << " of " << plan.counts.bonds
      << "\n  energy [J]: kinetic " << e.kinetic << ", bond " << e.bond << ", contact " << e.contact
      << ", broken " << e.broken;
  if (e.damped != 0)
    log << ", damped " << e.damped;
  if (e.friction != 0)
    log << ", friction " << e.friction;
  log << ", work in " << e.work << ", balance residual " << e.residual() << " ("
      << e.residual() / energy_scale(e) << " of the energy scale)\n"
      << "  output: " << r.output_path << " (+ .xmf, _series.csv)\n";
}

} // namespace

void print_plan(const RunPlan& plan, std::ostream& log) {
  const Simulation& sim = *plan.simulation;
  const CaseFile& cf = plan.source;
  const TimeStepChoice& ts = plan.time_step;
  log << std::setprecision(4) << "pmfrag " << kPmfragVersion << ": case '" << cf.name << "' ("
      << cf.path << ")\n"
      << "  lattice " << to_string(cf.model.specimen.lattice) << ", " << plan.counts.particles
      << " particles, " << plan.counts.bonds << " bonds, " << sim.model().classes.size() - 1
      << " bond classes, kernel " << sim.kernel_name() << " (" << bond_kernel_isa() << ")"
      << (sim.fused_kick() ? ", fused kick" : "") << ", " << omp_get_max_threads() << " threads\n";
  log << "  particles per phase:";
  for (const auto& [name, count] : plan.counts.particles_per_phase)
    log << " " << name << " " << count;
  log << "\n  bonds per type:";
  for (const auto& [name, count] : plan.counts.bonds_per_type)
    log << " " << name << " " << count;
  if (!plan.counts.particles_per_group.empty()) {
    log << "\n  particles per group:";
    for (const auto& [name, count] : plan.counts.particles_per_group)
      log << " " << name << " " << count;
  }
  log << "\n  time step dt = " << ts.dt << " s; stable bound 2/omega_max = " << ts.stable.bound
      << " s (Gershgorin, bonds at " << (1 - ts.stable.max_compression) << " r_rest"
      << (ts.contact_stiffness > 0 ? ", contacts included" : "")
      << "); margin bound/dt = " << ts.margin() << "\n"
      << "  " << plan.steps << " steps to t = " << cf.end_time << " s; "
      << plan.schedule.frame_times.size() << " frames, " << plan.schedule.series_rows
      << " series rows\n"
      << "  memory about " << megabytes(plan.memory_bytes) << "; output about "
      << megabytes(plan.bytes_per_frame * plan.schedule.frame_times.size()) << " of frames\n";
  for (const std::string& w : plan.warnings)
    log << "  warning: " << w << "\n";
}

RunSummary run(RunPlan& plan, const RunOptions& opt, std::ostream& log) {
  Simulation& sim = *plan.simulation;
  std::error_code ec;
  std::filesystem::create_directories(opt.out_dir, ec);
  if (ec)
    throw OutputError("cannot create output directory '" + opt.out_dir + "': " + ec.message());
  RunSummary r;
  const std::string stem = opt.run_file_stem.empty() ? plan.source.name : opt.run_file_stem;
  r.output_path = (std::filesystem::path(opt.out_dir) / (stem + ".h5")).string();
  r.checkpoint_path =
      opt.checkpoint_path.empty()
          ? (std::filesystem::path(opt.out_dir) / (plan.source.name + ".checkpoint.h5")).string()
          : opt.checkpoint_path;
  std::string case_toml = resolved_case_toml(plan, omp_get_max_threads());
  if (opt.resume)
    case_toml += "restarted_from = " + toml_string(opt.restarted_from) +
                 "\nrestart_step = " + std::to_string(sim.state().step) + "\n";
  ScheduledOutput out(r.output_path, plan, case_toml, opt.overwrite);
  if (opt.resume)
    out.resume_at(opt.resume_next_frame, opt.resume_next_series_row);

  // A checkpoint holds what the step needs and where the schedule stands; it is written
  // after the step's output (so no break event is pending) and after a flush of the run file.
  std::uint64_t next_checkpoint = 0; // index k: due at k * checkpoint_every
  if (opt.checkpoint_every > 0)
    next_checkpoint = first_index_after(sim.state().time, opt.checkpoint_every);
  double last_checkpoint_wall = 0;
  auto checkpoint = [&] {
    out.flush();
    CheckpointData c;
    c.case_toml = case_toml;
    c.case_path = plan.source.path;
    c.build_info = build_info();
    c.run_file = r.output_path;
    c.next_frame = out.next_frame();
    c.next_series_row = out.next_series_row();
    c.simulation = sim.snapshot();
    write_checkpoint(r.checkpoint_path, c);
    ++r.checkpoints;
  };

  Progress progress(log, plan.steps, opt.progress);
  const std::uint64_t first = sim.state().step;
  std::string failure = out.write_due(sim, false, false);
  double last_flush = 0.0; // series rows and breaks reach the disk at least every 10 s
  ThreadTuner tuner(omp_get_max_threads()); // N threads or 1, whichever steps faster now
  while (failure.empty() && sim.state().step < plan.steps) {
    tuner.before_step();
    sim.step();
    tuner.after_step();
    const std::uint64_t step = sim.state().step;
    const bool last = step == plan.steps;
    if (step % 100 == 0 || last) {
      failure = sim.health_check();
      if (!failure.empty()) {
        out.write_due(sim, true, true); // the last state
        break;
      }
      if (progress.elapsed() - last_flush > 10.0) {
        out.flush();
        last_flush = progress.elapsed();
      }
    }
    failure = out.write_due(sim, last, false);
    if (failure.empty() && opt.callback && opt.callback_every && step % opt.callback_every == 0 &&
        !opt.callback(sim)) {
      out.write_due(sim, true, true);
      r.stopped_by_callback = true;
      break;
    }
    if (failure.empty() && stop_requested()) {
      out.write_due(sim, true, true); // the last state
      checkpoint();
      r.stopped_by_signal = true;
      break;
    }
    const double half = 0.5 * sim.model().dt;
    if (failure.empty() && opt.checkpoint_every > 0 &&
        double(next_checkpoint) * opt.checkpoint_every <= sim.state().time + half) {
      checkpoint();
      next_checkpoint = std::max(next_checkpoint + 1,
                                 first_index_after(sim.state().time + half, opt.checkpoint_every));
    } else if (failure.empty() && opt.checkpoint_wall > 0 &&
               progress.elapsed() - last_checkpoint_wall >= opt.checkpoint_wall) {
      checkpoint();
      last_checkpoint_wall = progress.elapsed();
    }
    progress.update(step, sim.state().time, sim.state().broken_bonds);
  }
  progress.finish(sim.state().step, sim.state().time, sim.state().broken_bonds);
  out.flush();
  r.steps = sim.state().step - first;
  r.wall_seconds = progress.elapsed();
  r.energy = sim.energy();
  log << (failure.empty() && !r.stopped_by_signal ? "done" : "STOPPED") << ":\n";
  print_summary(plan, r, log);
  log << "  threads: " << tuner.summary() << "\n";
  if (r.checkpoints)
    log << "  checkpoints: " << r.checkpoints << ", the last at step " << sim.state().step << " in "
        << r.checkpoint_path << "\n";
  if (!failure.empty())
    throw InstabilityError(failure + "; the last state was written to " + r.output_path);
  if (r.stopped_by_signal)
    throw StoppedError("stopped on request (signal " + std::to_string(stop_signal()) +
                       ") at t = " + std::to_string(sim.state().time) + " s, step " +
                       std::to_string(sim.state().step) + "; the last state was written to " +
                       r.output_path + "; continue with: pmfrag run --restart " +
                       r.checkpoint_path);
  return r;
}

} // namespace pm
