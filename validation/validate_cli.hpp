// The `validate` command: `waves CASE.toml [--out DIR] [--threads N] [...]` (PM vs FEM wave
// validation, wave_validation.hpp). apps/pmfrag.cpp passes the words after `validate`.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace validation {

// Returns a pm::ExitCode (0 ok, also when a check fails: the checks are in the output and
// summary.json; 2 case/model, 3 unstable, 4 output, 6 internal). A bad command line throws
// pm::UsageError (apps/pmfrag.cpp points at the help that lists the options).
int run_validate_command(const std::vector<std::string>& args, std::ostream& out,
                         std::ostream& err);

extern const char* const kValidateUsage;

struct ReportRecord;

// One line per check of a validation ("pass"/"FAIL", value, reference, error, tolerance), as
// `validate waves` and `validate static` print them; returns how many pass.
int print_checks(const ReportRecord& record, std::ostream& out);

// "N of M checks pass; files in DIR"; returns the exit code: 0 when every check passes, else
// pm::kExitChecksFailed (8).
int print_verdict(int passed, const ReportRecord& record, const std::string& out_dir,
                  std::ostream& out);

} // namespace validation
