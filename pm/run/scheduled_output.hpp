// Writes a run's output when it is due: series rows (energies, probes) every series
// interval, break events with them, frames at the plan's frame times. Owns the run file.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "pm/output/run_writer.hpp"
#include "pm/run/run_plan.hpp"

namespace pm {

class ScheduledOutput {
public:
  // Creates the run file (OutputError if it exists and !overwrite, or cannot be written).
  ScheduledOutput(const std::string& h5_path, const RunPlan& plan, const std::string& case_toml,
                  bool overwrite);

  // Writes what is due at the simulation's current time: a series row when one is due (or
  // force_series: an extra row that does not move the schedule), a frame when one is due (or
  // force_frame, likewise). Returns the energy-balance
  // failure if the row shows a blow-up (residual above half the energy scale), else "".
  // A blow-up also writes the current state as a frame.
  std::string write_due(Simulation& sim, bool force_series, bool force_frame);
  void flush();
  const std::string& path() const { return writer_->path(); }

  // Where the schedule stands (checkpoints store it; a restart puts it back).
  std::uint64_t next_frame() const { return next_frame_; }
  std::uint64_t next_series_row() const { return next_series_row_; }
  void resume_at(std::uint64_t next_frame, std::uint64_t next_series_row);

private:
  const RunPlan& plan_;
  std::unique_ptr<RunWriter> writer_;
  std::size_t next_frame_ = 0;        // index into plan_.schedule.frame_times
  std::uint64_t next_series_row_ = 0; // row k is due at k * series_interval
};

// Index of the first event of a schedule with events at k * interval that falls after t:
// floor(t / interval) + 1. Due times come from their index, never from a running sum.
inline std::uint64_t first_index_after(double t, double interval) {
  return std::uint64_t(std::floor(t / interval)) + 1;
}

// The magnitude the energy balance is judged against [J].
double energy_scale(const EnergyLedger& e);

} // namespace pm
