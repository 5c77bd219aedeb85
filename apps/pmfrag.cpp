// The pmfrag command line: run a case file, or use the lattice <-> continuum bridge.
#include <cstdlib>
#include <iostream>
#include <string>
#include <unistd.h>
#include <vector>

#include "bridge/bridge_cli.hpp"
#include "bridge/case_targets.hpp"
#include "pm/build_info.hpp"
#include "pm/case/case_file.hpp"
#include "pm/case/toml_reader.hpp"
#include "pm/run/runner.hpp"

namespace {

const char* kUsage = R"(pmfrag - particle modeling of dynamic fragmentation

Usage:
  pmfrag run CASE.toml [--out DIR] [--threads N] [--no-progress] [--overwrite]
      (the progress line is shown when standard error is a terminal)
      Run a case file (TOML, SI units; keys in doc/case_file.md). Writes DIR/NAME.h5 with an
      XDMF sidecar DIR/NAME.xmf (open in ParaView) and DIR/NAME_series.csv.
  pmfrag check CASE.toml
      Read and validate a case file, print the resolved case, run nothing.
  pmfrag bridge forward|inverse|md-map|sweep ...
      Lattice parameters <-> continuum properties and the four-condition calibration
      (doc/bridge.md; `pmfrag bridge help` lists the options).
  pmfrag --help | --version

Exit codes:
  0 success   1 bad command line   2 bad case file   3 run went unstable   4 output error
)";

int usage_error(const std::string& msg) {
  std::cerr << "pmfrag: " << msg << "\n(see pmfrag --help)\n";
  return pm::kExitUsage;
}

int cmd_run(const std::vector<std::string>& args, bool check_only) {
  std::string case_path;
  pm::RunOptions opt;
  opt.progress = isatty(STDERR_FILENO) != 0; // no carriage-return redraws in logs and pipes
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&](const char* what) -> std::string {
      if (k + 1 >= args.size())
        throw std::invalid_argument(std::string(what) + " needs a value");
      return args[++k];
    };
    try {
      if (a == "--out")
        opt.out_dir = value("--out");
      else if (a == "--threads") {
        const std::string v = value("--threads");
        std::size_t used = 0;
        opt.threads = std::stoi(v, &used);
        if (used != v.size() || opt.threads < 1)
          throw std::invalid_argument("--threads expects a positive integer, got '" + v + "'");
      } else if (a == "--no-progress")
        opt.progress = false;
      else if (a == "--overwrite")
        opt.overwrite = true;
      else if (!a.empty() && a[0] == '-')
        return usage_error("unknown option '" + a + "'");
      else if (case_path.empty())
        case_path = a;
      else
        return usage_error("more than one case file given");
    } catch (const std::invalid_argument& e) {
      return usage_error(e.what());
    } catch (const std::out_of_range&) {
      return usage_error("--threads value out of range");
    }
  }
  if (case_path.empty())
    return usage_error("no case file given");
  pm::CaseFile cf;
  try {
    cf = pm::read_case_file(case_path);
    bridge::resolve_bond_targets(cf); // bond types given by E and sigma_t
  } catch (const pm::CaseError& e) {
    std::cerr << "pmfrag: " << e.what() << "\n";
    return pm::kExitCase;
  }
  if (check_only) {
    std::cout << cf.resolved_toml << "\n";
    return pm::kExitOk;
  }
  return pm::run_case(cf, opt, std::cerr);
}

} // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty())
    return usage_error("no command given");
  const std::string cmd = args[0];
  args.erase(args.begin());
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::cout << kUsage;
    return pm::kExitOk;
  }
  if (cmd == "--version") {
    std::cout << pm::build_info() << "\n";
    return pm::kExitOk;
  }
  if (cmd == "run")
    return cmd_run(args, false);
  if (cmd == "check")
    return cmd_run(args, true);
  if (cmd == "bridge") {
    const int code = bridge::run_bridge_command(args, std::cout, std::cerr);
    return code == 0 ? pm::kExitOk : (code == 2 ? pm::kExitUsage : pm::kExitCase);
  }
  return usage_error("unknown command '" + cmd + "'");
}
