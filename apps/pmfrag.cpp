// The pmfrag command line: run or check a case file, or use the lattice <-> continuum bridge.
// Every failure is a pm::Error caught once here (pm/errors.hpp); its exit code is the table
// in kUsage, the same for every subcommand.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <optional>
#include <string>
#include <unistd.h>
#include <vector>

#include "apps/report_command.hpp"
#include "bridge/bridge_cli.hpp"
#include "open/open_case.hpp"
#include "pm/build_info.hpp"
#if PMFRAG_WITH_FEM
#include "fem_reference/fem_cli.hpp"
#include "validation/calibrate_command.hpp"
#include "validation/validate_cli.hpp"
#endif
#include "pm/errors.hpp"
#include "pm/output/checkpoint_file.hpp"
#include "pm/run/option_values.hpp"
#include "pm/run/run_fragments.hpp"
#include "pm/run/run_plan.hpp"
#include "pm/run/runner.hpp"
#include "pm/run/stop_request.hpp"
#include "pm/run/threads.hpp"

namespace {

const char* kUsage = R"(pmfrag - particle modeling of dynamic fragmentation

Usage:
  pmfrag run CASE.toml [--out DIR] [--threads N] [--no-progress] [--overwrite]
             [--checkpoint-every T] [--checkpoint-wall S]
      Run a case file (TOML, SI units; keys in doc/case_file.md). Writes DIR/NAME.h5 with an
      XDMF sidecar DIR/NAME.xmf (open in ParaView) and DIR/NAME_series.csv. The progress line
      is shown when standard error is a terminal. Checkpoints go to DIR/NAME.checkpoint.h5
      every T seconds of simulated time and/or every S seconds of wall time, and always on a
      stop by SIGINT/SIGTERM.
  pmfrag run --restart CHECKPOINT.h5 [--out DIR] [--threads N] [...]
      Continue a run from a checkpoint, bitwise as if it had not stopped (any thread count).
      Writes a linked run file DIR/NAME_from_stepK.h5 holding the frames, series rows and
      break events after step K (DIR: the checkpoint's folder by default).
  pmfrag check CASE.toml
      Dry run: build the model, choose dt, report everything `run` would reject (with file and
      line) and what the case resolves to (counts per phase, bond type and group, dt, bound,
      margin, memory); then print the resolved case. Runs nothing, writes nothing.
  pmfrag fragments RUN.h5 [--at T] [--rule two-edge|connected] [--debris-below N]
                   [--phase NAME]... [--out DIR]
      Fragments of a run at its last frame (or the last frame at or before T): counts,
      masses, sizes, P50/P80, t10, specific energy, Rosin-Rammler and GGS fits; writes
      DIR/NAME_fragments.csv and DIR/NAME_passing.csv (DIR: beside the run file).
  pmfrag fem static|dynamic CASE.toml [--out DIR] [--refine N] [--degree 1|2] [...]
      The deal.II linear-elastic reference solve of a case's specimen (doc/fem.md;
      `pmfrag fem --help` lists the options): VTU/PVD for ParaView and an HDF5 record.
  pmfrag calibrate SPEC_OR_CASE.toml [--out DIR] [--threads N]
      Calibrate a bond to target properties and check it by virtual tests on pm-built
      specimens (static uniaxial test vs the bridge and the deal.II continuum, size, (p, q)
      and r0 sweeps), or test each phase of a case file (doc/calibration.md). Writes
      DIR/calibration.h5, CSV tables, calibrated_bond.toml and summary.json.
  pmfrag validate waves CASE.toml [--out DIR] [--threads N] [--mesh-size H] [...]
      A pulse on one face of a hex2d rectangle run by the engine and the FEM reference: probe
      histories, P/S arrivals against the analytic speeds, the PM-FEM L2 difference before
      the first reflection, the lattice dispersion; CSVs and DIR/summary.json
      (doc/validation.md; `pmfrag validate --help` lists the options).
  pmfrag bridge forward|inverse|md-map|sweep ...
      Lattice parameters <-> continuum properties and the four-condition calibration
      (doc/bridge.md; `pmfrag bridge help` lists the options).
  pmfrag report DIR [--out FILE_OR_DIR]
      HTML report (DIR/report/report.html, one file + figures/, no network) and its Markdown
      twin report.md of a workflow's directory (its summary.json: checks with the verdict,
      figures, limits, result TOML, inputs, versions, files) or of a plain run directory
      (snapshots by phase, damage and force with the bonds, probes, energy ledger, breaks;
      3-D as mid-plane slices). --out DIR or --out FILE.html puts it elsewhere (doc/report.md).
  pmfrag --help | --version

Threads:
  --threads N (default: the number of cores) sets the OpenMP threads of the run. Unless you
  set OMP_WAIT_POLICY or GOMP_SPINCOUNT yourself, idle threads spin only briefly before they
  sleep (GOMP_SPINCOUNT=20000), and the run keeps measuring whether N threads or one steps
  faster on the machine as it is and uses the faster (PMFRAG_TUNE_THREADS=0 turns that
  off). Results are bitwise the same for every thread count (doc/benchmarks.md).

Exit codes (every subcommand):
  0 success            1 bad command line     2 bad case file or model
  3 run went unstable (the last state is written)       4 file could not be read or written
  5 not enough memory  6 internal error (a defect in pmfrag; please report it)
  7 stopped by SIGINT or SIGTERM after a step, the last state written (a second signal
    stops at once)
  8 calibrate / validate: every output is written, but a check is outside its tolerance
)";

struct RunArgs {
  std::string case_path;
  std::string restart; // checkpoint to continue from
  bool out_given = false;
  pm::RunOptions options;
  int threads = 0;
};

RunArgs parse_run_args(const std::vector<std::string>& args) {
  RunArgs r;
  r.options.progress = isatty(STDERR_FILENO) != 0; // no carriage-return redraws in logs
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&]() -> const std::string& { return pm::option_value(args, k); };
    if (a == "--out") {
      r.options.out_dir = value();
      r.out_given = true;
    } else if (a == "--checkpoint-every" || a == "--checkpoint-wall") {
      const double t = pm::option_number(a, value());
      if (!(t > 0))
        throw pm::UsageError(a + " expects a positive number of seconds");
      (a == "--checkpoint-every" ? r.options.checkpoint_every : r.options.checkpoint_wall) = t;
    } else if (a == "--restart") {
      r.restart = value();
    } else if (a == "--threads") {
      r.threads = pm::option_thread_count(a, value());
    } else if (a == "--no-progress") {
      r.options.progress = false;
    } else if (a == "--overwrite") {
      r.options.overwrite = true;
    } else if (!a.empty() && a[0] == '-') {
      throw pm::UsageError("unknown option '" + a + "'");
    } else if (r.case_path.empty()) {
      r.case_path = a;
    } else {
      throw pm::UsageError("more than one case file given ('" + r.case_path + "' and '" + a + "')");
    }
  }
  if (r.case_path.empty() && r.restart.empty())
    throw pm::UsageError("no case file given");
  if (!r.case_path.empty() && !r.restart.empty())
    throw pm::UsageError("give a case file or --restart CHECKPOINT, not both (the checkpoint "
                         "holds its case)");
  return r;
}

int cmd_run(const std::vector<std::string>& args) {
  RunArgs a = parse_run_args(args);
  pm::set_thread_count(a.threads);
  pm::RunPlan plan;
  if (a.restart.empty()) {
    plan = pm::open_plan_file(a.case_path);
  } else {
    pm::ResumedPlan r = pm::resume_plan(a.restart);
    if (!a.out_given)
      a.options.out_dir.clear(); // beside the checkpoint
    pm::set_resume_options(r.at, a.options);
    std::cerr << "pmfrag: restart from " << a.restart << " at t = " << r.at.time << " s (step "
              << r.at.step << "; it continues run file " << r.at.run_file << ")\n";
    plan = std::move(r.plan);
  }
  pm::print_plan(plan, std::cerr);
  pm::install_stop_handlers(); // SIGINT/SIGTERM: finish the step, write, exit 7
  pm::run(plan, a.options, std::cerr);
  return pm::kExitOk;
}

int cmd_check(const std::vector<std::string>& args) {
  const RunArgs a = parse_run_args(args);
  if (!a.restart.empty())
    throw pm::UsageError("check takes a case file, not --restart");
  const pm::RunPlan plan = pm::open_plan_file(a.case_path);
  pm::print_plan(plan, std::cerr);
  std::cerr << "check: the case is valid; `pmfrag run` would accept it\n";
  std::cout << pm::resolved_case_toml(plan, pm::thread_count()) << "\n";
  return pm::kExitOk;
}

int cmd_fragments(const std::vector<std::string>& args) {
  std::string run_path, out_dir;
  std::optional<double> at;
  pm::FragmentOptions options;
  std::vector<std::string> phases;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&]() -> const std::string& { return pm::option_value(args, k); };
    if (a == "--at") {
      at = pm::option_number(a, value());
    } else if (a == "--rule") {
      const std::string r = value();
      if (r == "two-edge")
        options.rule = pm::FragmentRule::TwoEdgeConnected;
      else if (r == "connected")
        options.rule = pm::FragmentRule::Connected;
      else
        throw pm::UsageError("--rule expects two-edge or connected, got '" + r + "'");
    } else if (a == "--debris-below") {
      const double d = pm::option_number(a, value());
      if (!(d >= 1 && d == std::floor(d) && d < 1e9))
        throw pm::UsageError("--debris-below expects a whole number of particles >= 1");
      options.debris_below = std::size_t(d);
    } else if (a == "--phase") {
      phases.push_back(value());
    } else if (a == "--out") {
      out_dir = value();
    } else if (!a.empty() && a[0] == '-') {
      throw pm::UsageError("unknown option '" + a + "'");
    } else if (run_path.empty()) {
      run_path = a;
    } else {
      throw pm::UsageError("more than one run file given");
    }
  }
  if (run_path.empty())
    throw pm::UsageError("no run file given");
  pm::RunReader run = [&] {
    try {
      return pm::RunReader(run_path);
    } catch (const pm::Error&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw pm::OutputError(e.what());
    }
  }();
  const pm::RunFragments f = pm::fragments_of_run(run, at, options, phases);
  pm::print_fragment_summary(f, std::cout);
  const std::filesystem::path stem = std::filesystem::path(run_path).stem();
  const std::filesystem::path dir = out_dir.empty() ? std::filesystem::path(run_path).parent_path()
                                                    : std::filesystem::path(out_dir);
  std::error_code ec;
  if (!dir.empty())
    std::filesystem::create_directories(dir, ec);
  const std::string frag_csv = (dir / (stem.string() + "_fragments.csv")).string();
  const std::string pass_csv = (dir / (stem.string() + "_passing.csv")).string();
  std::ofstream a(frag_csv), b(pass_csv);
  if (!a || !b)
    throw pm::OutputError("cannot write " + frag_csv + " or " + pass_csv);
  pm::write_fragments_csv(f, run.dim(), a);
  pm::write_passing_csv(f, b);
  a.close();
  b.close();
  if (!a || !b)
    throw pm::OutputError("writing " + frag_csv + " or " + pass_csv + " failed");
  std::cout << "  written: " << frag_csv << ", " << pass_csv << "\n";
  return pm::kExitOk;
}

int dispatch(std::vector<std::string> args) {
  if (args.empty())
    throw pm::UsageError("no command given");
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
    return cmd_run(args);
  if (cmd == "check")
    return cmd_check(args);
  if (cmd == "fragments")
    return cmd_fragments(args);
  if (cmd == "fem") {
#if PMFRAG_WITH_FEM
    return fem::run_fem_command(args, std::cout, std::cerr);
#else
    throw pm::UsageError("this pmfrag was built without the FEM reference (PMFRAG_BUILD_FEM=OFF)");
#endif
  }
  if (cmd == "calibrate" || cmd == "validate") {
#if PMFRAG_WITH_FEM
    return cmd == "calibrate" ? validation::run_calibrate_command(args, std::cout, std::cerr)
                              : validation::run_validate_command(args, std::cout, std::cerr);
#else
    throw pm::UsageError("this pmfrag was built without the FEM reference (PMFRAG_BUILD_FEM=OFF)");
#endif
  }
  if (cmd == "bridge")
    return bridge::run_bridge_command(args, std::cout, std::cerr);
  if (cmd == "report")
    return pmfrag_app::run_report_command(args);
  throw pm::UsageError("unknown command '" + cmd + "'");
}

} // namespace

int main(int argc, char** argv) {
  pm::apply_default_wait_policy(argv); // may re-execute this program once (threads.hpp)
  try {
    return dispatch(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const pm::UsageError& e) {
    std::cerr << "pmfrag: " << e.what() << "\n(see pmfrag --help)\n";
    return e.exit_code();
  } catch (const pm::Error& e) {
    std::cerr << "\npmfrag: " << e.kind() << ": " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::bad_alloc&) {
    std::cerr << "\npmfrag: resource error: not enough memory for this case (pmfrag check "
                 "prints its memory estimate)\n";
    return pm::kExitResources;
  } catch (const std::exception& e) {
    std::cerr << "\npmfrag: internal error: " << e.what()
              << "\n  this is a defect in pmfrag; please report it with the case file\n";
    return pm::kExitInternal;
  } catch (...) {
    std::cerr << "\npmfrag: internal error: unknown exception\n";
    return pm::kExitInternal;
  }
}
