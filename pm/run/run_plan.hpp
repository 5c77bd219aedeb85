// A run ready to start: the model built from a case, its dt chosen (pm/time_step.hpp), probes
// and the output schedule resolved, every problem `pmfrag run` would reject found. The CLI
// runner, `pmfrag check`, the Python module, the tests and the bench all start from one, so
// dt, the contact stiffness and the schedule are decided in one place.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "pm/case/case_file.hpp"
#include "pm/run/probes.hpp"
#include "pm/simulation.hpp"
#include "pm/time_step.hpp"

namespace pm {

// Counts `pmfrag check` prints: what the case resolves to.
struct ModelCounts {
  std::size_t particles = 0;
  std::size_t bonds = 0; // intact at t = 0
  std::vector<std::pair<std::string, std::size_t>> particles_per_phase;
  std::vector<std::pair<std::string, std::size_t>> bonds_per_type;
  std::vector<std::pair<std::string, std::size_t>> particles_per_group;
};

// When output is due: frame k at frame_times[k]; series row k at k * series_interval. Due
// times are computed from their index, never accumulated.
struct OutputSchedule {
  std::vector<double> frame_times; // [s]
  double series_interval = 0;      // [s]
  std::uint64_t series_rows = 0;   // rows up to end_time
};

// Bounds on what a case may ask for; past them the case is rejected with the key named.
inline constexpr std::uint64_t kMaxSteps = 1'000'000'000'000ull;
inline constexpr std::size_t kMaxFrames = 100'000;
inline constexpr std::uint64_t kMaxSeriesRows = 100'000'000ull;

struct RunPlan {
  CaseFile source; // the case the plan was made from (bond targets already resolved)
  TimeStepChoice time_step;
  std::uint64_t steps = 0; // ceil(end_time / dt)
  std::vector<ResolvedProbe> probes;
  OutputSchedule schedule;
  ModelCounts counts;
  std::vector<std::string> warnings;      // harmless but suspicious (printed by run and check)
  std::size_t memory_bytes = 0;           // estimated resident memory of the run [B]
  std::size_t bytes_per_frame = 0;        // on disk [B]
  std::unique_ptr<Simulation> simulation; // at t = 0, dt set
};

// Builds the plan. Throws CaseError naming file:line of the responsible key (or the file),
// listing every problem found, not only the first, where the stages allow it.
RunPlan make_run_plan(const CaseFile& cf);

// The resolved case plus the values derived at run time ([resolved]: dt, bound, counts,
// kernel, threads), as stored in the run file.
std::string resolved_case_toml(const RunPlan& plan, int threads);

// Estimated memory a run of n particles with this plan's layout needs [B].
std::size_t estimate_state_bytes(const State& state);

} // namespace pm
