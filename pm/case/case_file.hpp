// A pmfrag case file (TOML, SI units) read into the model description and run settings.
// Every key is documented in doc/case_file.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pm/model_builder.hpp"

namespace pm {

struct ProbeSpec {
  enum class Kind { Point, Group };
  std::string name;
  Kind kind = Kind::Point;
  Vec3 at{0, 0, 0};  // point probe: the particle nearest to this point at t = 0 [m]
  std::string group; // group probe: resultant over the group
};

struct TimeStepSpec {
  double safety = 0.5;          // dt = safety * bound
  double max_compression = 0.1; // smallest expected bond length (1 - c) r_rest
  std::optional<double> dt;     // explicit dt [s]; must not exceed the bound
};

struct OutputSpec {
  std::vector<double> frame_times;      // [s] explicit snapshot times
  std::optional<double> frame_interval; // [s]
  double series_interval = 0;           // [s]; 0: every 100 steps
  bool breaks = true;                   // write break events
};

struct CaseFile {
  std::string path;
  std::string name;
  double end_time = 0; // [s]
  TimeStepSpec time_step;
  ModelSpec model;
  std::vector<ProbeSpec> probes;
  OutputSpec output;
  std::string resolved_toml; // the case with every default written in
};

// Reads and validates a case file. Throws CaseError ("file:line:col: [table] key: expected
// ...") for syntax errors, unknown keys, missing required keys and bad values.
CaseFile read_case_file(const std::string& path);

} // namespace pm
