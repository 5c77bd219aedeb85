// `pmfrag validate isotropy CASE.toml [...]`: the elastic isotropy of the case's base-phase
// material (network_isotropy.hpp), over several network seeds for random networks.
// validate_cli.cpp dispatches the words after `validate` here.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace validation {

// args[0] is "isotropy". Returns 0 when the spread of the seed-averaged E over the six
// directions is within the tolerance, 8 (pm::kExitChecksFailed) when not; throws pm::Error for
// usage, case and model errors.
int run_validate_isotropy(const std::vector<std::string>& args, std::ostream& out,
                          std::ostream& err);

extern const char* const kValidateIsotropyUsage;

} // namespace validation
