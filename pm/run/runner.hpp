// Runs a case end to end: build, choose dt, integrate to end_time, write frames, breaks,
// probe and energy series, print progress and a summary. Returns a process exit code.
#pragma once

#include <ostream>
#include <string>

#include "pm/case/case_file.hpp"
#include "pm/errors.hpp"

namespace pm {

struct RunOptions {
  std::string out_dir = ".";
  int threads = 0;        // 0: OpenMP default
  bool progress = true;   // progress bar on the log stream
  bool overwrite = false; // replace an existing run file
};

int run_case(const CaseFile& cf, const RunOptions& options, std::ostream& log);

} // namespace pm
