// `pmfrag calibrate SPEC_OR_CASE.toml [--out DIR] [--threads N]` (doc/calibration.md): the
// elastic half of the calibration workflow. A spec ([calibrate] table) is calibrated by the
// bridge (bridge::calibrate), then checked by virtual tests on pm-built specimens: the
// uniaxial elastic test (elastic_test.hpp) against the bridge and the deal.II continuum
// (fem_comparison.hpp), and the sweeps over specimen size, (p, q) and r0. A case file
// instead (no [calibrate]) gets the virtual elastic test on each phase's own bond type.
// Writes DIR/calibration.h5, the CSV tables, calibrated_bond.toml (spec only) and
// summary.json (report_record.hpp, kind "calibration").
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "validation/calibration_spec.hpp"
#include "validation/report_record.hpp"

namespace validation {

struct CalibrateOptions {
  std::string out_dir = "calibration";
  int threads = 0; // 0: leave the thread count alone
};

// The workflows; both write every file into options.out_dir (created) and return the record
// written to summary.json. Throw pm::Error kinds.
ReportRecord run_spec_calibration(const CalibrationSpec& spec, const CalibrateOptions& options,
                                  std::ostream& log);
ReportRecord run_case_calibration(const std::string& case_path, const CalibrateOptions& options,
                                  std::ostream& log);

// args: the words after `calibrate`. Returns 0 or throws pm::Error (UsageError for a bad
// command line); apps/pmfrag.cpp catches. Its usage is the calibrate entry of
// apps/command_table.hpp.
int run_calibrate_command(const std::vector<std::string>& args, std::ostream& out,
                          std::ostream& err);

} // namespace validation
