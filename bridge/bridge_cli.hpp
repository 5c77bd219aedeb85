// The `pmfrag bridge ...` subcommands: forward, inverse, md-map, sweep.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace bridge {

// args: what follows `pmfrag bridge`. Returns 0 on success, 2 on bad arguments or a target
// that cannot be met (message on err), 1 on any other failure.
int run_bridge_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

// The options of one command (forward, inverse, md-map, sweep), or of all when empty; the
// text `pmfrag bridge [COMMAND] --help` shows after the bridge's block of the command table.
std::string bridge_usage(const std::string& command = "");

} // namespace bridge
