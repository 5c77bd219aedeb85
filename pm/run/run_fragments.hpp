// Fragments of a run file's frame, and their CSV tables: what `pmfrag fragments RUN.h5`
// computes from any run (pm/fragments.hpp does the analysis).
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include "pm/fragments.hpp"
#include "pm/output/run_reader.hpp"

namespace pm {

struct RunFragments {
  std::size_t frame = 0; // index into RunReader::frames()
  double time = 0;       // [s]
  std::uint64_t step = 0;
  std::vector<std::uint32_t> particles; // run-file index of each analysed particle
  double specimen_mass = 0;             // [kg]
  // Specific input energy Ecs [J/kg]: (initial kinetic energy + boundary work up to the
  // frame) per unit specimen mass, from the energy ledger in the series; 1 kWh/t = 3600 J/kg.
  double specific_energy = 0;
  FragmentAnalysis analysis;
};

// The frame at time `at` (the last frame at or before it; the last frame if absent). The
// intact bonds are the lattice's minus those broken up to the frame's step. Throws
// OutputError if the file holds no frame, UsageError if `at` precedes the first frame.
// `phases` (if not empty) restricts the analysis to the particles of those phases and the
// bonds among them (e.g. the ore of a drop-weight test, without the plates); the specific
// energy is then per unit mass of those phases.
RunFragments fragments_of_run(const RunReader& run, std::optional<double> at,
                              const FragmentOptions& options,
                              const std::vector<std::string>& phases = {});

// One line per fragment: rank, particles, mass, size, centre, velocity, debris.
void write_fragments_csv(const RunFragments& f, int dim, std::ostream& out);
// The distribution: passing curve (size, fraction) rows.
void write_passing_csv(const RunFragments& f, std::ostream& out);
// The summary table printed by `pmfrag fragments`. The Rosin-Rammler and GGS fits are
// printed only with at least kFitMinSizes distinct sizes whose passing fraction is strictly
// between kFitPassingLow and kFitPassingHigh (else "not fitted: only k sizes"), and a d63 or
// dmax beyond the original size is flagged; the report's fragment section uses the same rule.
inline constexpr std::size_t kFitMinSizes = 6;
inline constexpr double kFitPassingLow = 0.05, kFitPassingHigh = 0.95;
void print_fragment_summary(const RunFragments& f, std::ostream& out);

} // namespace pm
