// `pmfrag report DIR_OR_RUN.h5 [--out FILE_OR_DIR]`: runs the Python renderer
// (report/pmfrag_report, doc/report.md) with Debian's /usr/bin/python3 and returns its exit
// code.
#pragma once

#include <string>
#include <vector>

namespace pmfrag_app {

// Throws pm::UsageError (no DIR, unknown option) or pm::OutputError (DIR missing, neither
// summary.json nor a run file in it, renderer or interpreter not found); otherwise the
// renderer's exit code (0, 1, 4 or 6 of the table in pm/errors.hpp).
int run_report_command(const std::vector<std::string>& args);

} // namespace pmfrag_app
