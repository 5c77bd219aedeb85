// The `validate` command: `waves CASE.toml [--out DIR] [--threads N] [...]` (PM vs FEM wave
// validation, wave_validation.hpp). apps/pmfrag.cpp passes the words after `validate`.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace validation {

// Returns a pm::ExitCode (0 ok, also when a check fails: the checks are in the output and
// summary.json; 1 usage, 2 case/model, 3 unstable, 4 output, 6 internal).
int run_validate_command(const std::vector<std::string>& args, std::ostream& out,
                         std::ostream& err);

extern const char* const kValidateUsage;

} // namespace validation
