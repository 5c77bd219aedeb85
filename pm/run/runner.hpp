// Runs a case end to end: build, choose dt, integrate to end_time, write frames, breaks,
// probe and energy series, print progress and a summary. Returns a process exit code.
#pragma once

#include <ostream>
#include <string>

#include "pm/case/case_file.hpp"

namespace pm {

// Exit codes scripts can rely on.
enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 1,    // bad command line
  kExitCase = 2,     // bad case file (message names file, line and key)
  kExitUnstable = 3, // the run went unstable; the last state was written
  kExitIo = 4,       // output could not be written
};

struct RunOptions {
  std::string out_dir = ".";
  int threads = 0;        // 0: OpenMP default
  bool progress = true;   // progress bar on the log stream
  bool overwrite = false; // replace an existing run file
};

int run_case(const CaseFile& cf, const RunOptions& options, std::ostream& log);

} // namespace pm
