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

} // namespace validation
