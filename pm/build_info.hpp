// Version and build provenance, recorded in every output file.
#pragma once

#include <string>

namespace pm {

inline constexpr const char* kPmfragVersion = "0.1.0";
// Compiler, flags, build type and source revision, as one line.
std::string build_info();

} // namespace pm
