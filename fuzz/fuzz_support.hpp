// Shared pieces of the libFuzzer targets (doc/robustness.md): the size guard that keeps a
// fuzzed case small enough to build in milliseconds, a scratch file per process, and the
// one way a target reports a finding that is not a crash (an exception that is not pm::Error).
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

#include "pm/case/case_file.hpp"

namespace fuzz {

// Lattice sites the specimen's bounding box spans (an upper bound on the particles). The
// engine refuses only what does not fit in memory; a fuzzer needs far smaller models to run
// thousands of inputs a second, so targets skip cases above their own limit.
double lattice_sites_bound(const pm::CaseFile& cf);

// A file under $TMPDIR (or /tmp) unique to this process, holding `size` bytes of `data`.
std::string write_scratch(const std::string& stem, const std::uint8_t* data, std::size_t size);

// Every failure a user can cause must be a pm::Error; anything else is a defect: print it
// and abort so libFuzzer records the input.
[[noreturn]] void unexpected(const char* target, const std::exception& e);
[[noreturn]] void unexpected(const char* target);

} // namespace fuzz
