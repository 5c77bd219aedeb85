// Runs a plan to its end time: steps, writes output when due, guards against instability,
// prints a header, a progress line and a summary. The loop a newcomer reads first.
#pragma once

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>

#include "pm/errors.hpp"
#include "pm/run/run_plan.hpp"

namespace pm {

struct RunOptions {
  std::string out_dir = ".";
  bool progress = true;   // progress line on the log stream
  bool overwrite = false; // replace an existing run file
  // Called every callback_every steps (0: never) after the step's output; returning false
  // stops the run there (its last state is written as a frame).
  std::uint64_t callback_every = 0;
  std::function<bool(const Simulation&)> callback;
  // Checkpoints (pm/output/checkpoint_file.hpp) every checkpoint_every of simulated time
  // and/or checkpoint_wall of wall time [s] (0: off), to checkpoint_path (default
  // OUT/NAME.checkpoint.h5). A stop on request always writes one.
  double checkpoint_every = 0;
  double checkpoint_wall = 0;
  std::string checkpoint_path;
  // The run file's stem (default: the case's name); a restart writes a linked file.
  std::string run_file_stem;
  // Restart: the schedule's position from the checkpoint (the plan's simulation is restored).
  bool resume = false;
  std::uint64_t resume_next_frame = 0, resume_next_series_row = 0;
  std::string restarted_from; // recorded in the run file's [resolved] table
};

struct RunSummary {
  std::uint64_t steps = 0; // steps taken
  double wall_seconds = 0;
  EnergyLedger energy;
  std::string output_path; // the run file
  bool stopped_by_callback = false;
  bool stopped_by_signal = false; // (run() then throws StoppedError)
  std::uint64_t checkpoints = 0;  // checkpoints written
  std::string checkpoint_path;
};

// Advances plan.simulation to end_time (from wherever it stands). Throws OutputError if the
// run file cannot be written, InstabilityError (after writing the last state) if the run
// goes unstable, StoppedError (after writing the last state) if a stop was requested
// (pm/run/stop_request.hpp).
RunSummary run(RunPlan& plan, const RunOptions& options, std::ostream& log);

// The header `pmfrag run` and `pmfrag check` print: counts, dt, bound and margin, warnings.
void print_plan(const RunPlan& plan, std::ostream& log);

} // namespace pm
