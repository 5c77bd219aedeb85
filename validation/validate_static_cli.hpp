// `pmfrag validate static CASE.toml [...]`: the command line of static_validation.hpp.
// validate_cli.cpp dispatches the words after `validate` here.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace validation {

// args[0] is "static". Returns 0 when every check passed, 8 (pm::kExitChecksFailed) when
// everything was written but a check failed; throws pm::Error for usage, case, model and
// output errors (the caller maps them to exit codes).
int run_validate_static(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

extern const char* const kValidateStaticUsage;

} // namespace validation
