// A pmfrag case file (TOML, SI units) read into the model description and run settings.
// Every key is documented in doc/case_file.md.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "pm/model_builder.hpp"
#include "pm/time_step.hpp"

namespace pm {

struct ProbeSpec {
  enum class Kind { Point, Group };
  std::string name;
  Kind kind = Kind::Point;
  Vec3 at{0, 0, 0};  // point probe: the particle nearest to this point at t = 0 [m]
  std::string group; // group probe: resultant over the group
};

struct OutputSpec {
  std::vector<double> frame_times;      // [s] explicit snapshot times
  std::optional<double> frame_interval; // [s]
  double series_interval = 0;           // [s]; 0: every 100 steps
  bool breaks = true;                   // write break events
};

// run.name names the run's files (NAME.h5, NAME.checkpoint.h5.tmp, a restart's
// NAME_from_stepK_series.csv): at most this many bytes, so each stays within 255.
constexpr std::size_t kMaxRunNameBytes = 200;

struct CaseFile {
  std::string path;
  std::string name;
  double end_time = 0; // [s]
  TimeStepSpec time_step;
  ModelSpec model;
  std::vector<ProbeSpec> probes;
  OutputSpec output;
  std::string resolved_toml; // the case with every default written in
  // "file:line:col" of the case items a later stage may reject, keyed by the subject names
  // of ModelError ("group.NAME", "bond.NAME", "boundary.NAME", "probe.NAME", "time_step.dt",
  // "specimen", "lattice", "run.end_time", "output.frame_interval", ...).
  std::map<std::string, std::string> locations;
  // Where a subject is declared; the file itself if it has no location.
  std::string location_of(const std::string& subject) const;
};

// Reads and validates a case file. Throws CaseError ("file:line:col: [table] key: expected
// ...") for syntax errors, unknown keys, missing required keys and bad values.
CaseFile read_case_file(const std::string& path);
// The same from TOML text (path names it in messages and resolves relative CSV paths).
CaseFile read_case_text(const std::string& text, const std::string& path);
// The same from a parsed table (e.g. built or overridden in code; keys without a source
// position are reported by path and key only).
CaseFile read_case_table(toml::table root, const std::string& path);

} // namespace pm
