// The `fem` command: `static CASE.toml [options]` and `dynamic CASE.toml [options]` solve a
// pm case as a linear-elastic continuum and write VTU (+ PVD) and HDF5 files. The lead
// wires it into apps/pmfrag.cpp as `pmfrag fem ...`.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace fem {

// args: the words after `fem`. Returns a pm::ExitCode (0 ok, 2 case, 3 unstable, 4 output,
// 6 internal); messages go to err, the header and summary to out. A bad command line throws
// pm::UsageError (apps/pmfrag.cpp points at the help that lists the options).
int run_fem_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

extern const char* const kFemUsage;

} // namespace fem
