#include "scheduled_output.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "pm/build_info.hpp"
#include "pm/errors.hpp"
#include "pm/output/run_layout.hpp"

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

// Runs a writer operation; its std::runtime_error becomes an OutputError.
template <class Fn> auto guarded(Fn&& fn) {
  try {
    return fn();
  } catch (const Error&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw OutputError(e.what());
  }
}

} // namespace

double energy_scale(const EnergyLedger& e) {
  return std::max({std::abs(e.initial), std::abs(e.work), e.kinetic + std::abs(e.bond), 1e-300});
}

ScheduledOutput::ScheduledOutput(const std::string& h5_path, const RunPlan& plan,
                                 const std::string& case_toml, bool overwrite)
    : plan_(plan) {
  if (!overwrite)
    for (const std::string& f :
         {h5_path, run_layout::xdmf_path(h5_path), run_layout::csv_path(h5_path)})
      if (std::filesystem::exists(f))
        throw OutputError(f + " exists: pmfrag does not replace run files unless asked "
                              "(--overwrite on the command line, overwrite=True in Python)");
  RunMetadata meta;
  meta.case_toml = case_toml;
  meta.case_path = plan.source.path;
  meta.build_info = build_info();
  meta.series_columns = series_columns(plan.probes, plan.simulation->state().particles.dim);
  meta.overwrite = overwrite;
  writer_ = guarded([&] { return std::make_unique<RunWriter>(h5_path, *plan.simulation, meta); });
}

std::string ScheduledOutput::write_due(Simulation& sim, bool force_series, bool force_frame) {
  const double t = sim.state().time;
  const double half = 0.5 * sim.model().dt;
  const double interval = plan_.schedule.series_interval;
  std::string failure;
  const bool series_due = double(next_series_row_) * interval <= t + half;
  if (series_due || force_series) {
    const EnergyLedger e = sim.energy();
    guarded([&] { writer_->append_series(series_row(sim, e, plan_.probes)); });
    if (std::abs(e.residual()) > 0.5 * energy_scale(e)) {
      std::ostringstream why;
      why << "energy blow-up at t = " << t << " s (step " << sim.state().step
          << "): the balance residual " << e.residual() << " J exceeds half the energy scale "
          << energy_scale(e) << " J";
      failure = why.str();
    }
    const std::vector<BreakEvent> events = sim.take_break_events();
    if (plan_.source.output.breaks)
      guarded([&] { writer_->append_break_events(events); });
    // The next row is the first whose due time lies after t (by index, not accumulation).
    if (series_due)
      next_series_row_ = std::max(next_series_row_ + 1, first_index_after(t + half, interval));
  }
  const std::vector<double>& frames = plan_.schedule.frame_times;
  bool frame = false;
  while (next_frame_ < frames.size() && frames[next_frame_] <= t + half) {
    frame = true;
    ++next_frame_;
  }
  if (frame || force_frame || !failure.empty()) {
    guarded([&] { writer_->write_frame(sim); });
    flush();
  }
  return failure;
}

void ScheduledOutput::resume_at(std::uint64_t next_frame, std::uint64_t next_series_row) {
  next_frame_ = next_frame;
  next_series_row_ = next_series_row;
}

void ScheduledOutput::flush() {
  guarded([&] { writer_->flush(); });
}

} // namespace pm
