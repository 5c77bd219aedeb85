#include "validation/validate_cli.hpp"

#include <iomanip>
#include <iostream>

#include "open/open_case.hpp"
#include "pm/errors.hpp"
#include "pm/run/option_values.hpp"
#include "validation/isotropy_cli.hpp"
#include "validation/validate_static_cli.hpp"
#include "validation/wave_validation.hpp"

namespace validation {

const char* const kValidateUsage =
    "usage: pmfrag validate waves CASE.toml [--out DIR] [--threads N] [--mesh-size H]\n"
    "                             [--degree 1|2] [--fraction F] [--l2-tolerance X]\n"
    "  A pulse on one face of a hex2d rectangle run by the engine and the FEM reference with\n"
    "  the same loading: probe histories (DIR/waves_PROBE_L.csv, _T.csv), P and S arrivals\n"
    "  against the analytic speeds (arrivals.csv), the PM-FEM L2 difference before the first\n"
    "  reflection, the lattice dispersion (dispersion.csv) and DIR/summary.json for `pmfrag\n"
    "  report` (doc/validation.md). DIR defaults to NAME_waves.\n"
    "  --mesh-size H   FEM element size [m] (default r0)     --degree   FEM order (default 1)\n"
    "  --fraction F    detector level, fraction of the peak (default 0.5)\n"
    "  --l2-tolerance X  pass limit of the relative L2 (default 0.03)\n";

int print_checks(const ReportRecord& record, std::ostream& out) {
  int passed = 0;
  for (const Check& c : record.checks) {
    passed += c.pass;
    out << "  " << (c.pass ? "pass " : "FAIL ") << c.quantity << ": " << c.value << " vs "
        << c.reference << " " << c.unit << ", error " << c.error << " (tolerance " << c.tolerance
        << ")\n";
  }
  return passed;
}

int print_verdict(int passed, const ReportRecord& record, const std::string& out_dir,
                  std::ostream& out) {
  out << "  " << passed << " of " << record.checks.size() << " checks pass; files in " << out_dir
      << "\n";
  return passed == int(record.checks.size()) ? pm::kExitOk : pm::kExitChecksFailed;
}

namespace {

int run_waves(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  WaveOptions opt;
  std::string case_path;
  bool out_given = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& { return pm::option_value(args, i); };
    if (a == "--out") {
      opt.out_dir = value(), out_given = true;
    } else if (a == "--threads") {
      opt.threads = pm::option_thread_count(a, value());
    } else if (a == "--mesh-size") {
      opt.fem_mesh_size = pm::option_number(a, value());
      if (!(opt.fem_mesh_size > 0))
        throw pm::UsageError("--mesh-size must be positive");
    } else if (a == "--degree") {
      const double d = pm::option_number(a, value());
      if (d != 1 && d != 2)
        throw pm::UsageError("--degree must be 1 or 2");
      opt.fem_degree = static_cast<unsigned>(d);
    } else if (a == "--fraction") {
      opt.fraction = pm::option_number(a, value());
      if (!(opt.fraction > 0 && opt.fraction < 1))
        throw pm::UsageError("--fraction must lie in (0, 1)");
    } else if (a == "--l2-tolerance") {
      opt.l2_tolerance = pm::option_number(a, value());
      if (!(opt.l2_tolerance > 0))
        throw pm::UsageError("--l2-tolerance must be positive");
    } else if (!a.empty() && a[0] == '-') {
      throw pm::UsageError("unknown option '" + a + "'");
    } else if (case_path.empty()) {
      case_path = a;
    } else {
      throw pm::UsageError("more than one case file given");
    }
  }
  if (case_path.empty())
    throw pm::UsageError("no case file given");
  const pm::CaseFile cf = pm::open_case_file(case_path);
  if (!out_given)
    opt.out_dir = cf.name + "_waves";
  const WaveResult r = run_wave_validation(cf, opt, err);
  const double r0 = cf.model.specimen.r0;
  out << std::setprecision(5) << "pmfrag validate waves: case '" << cf.name << "' (" << cf.path
      << ")\n  c_L = " << r.c_L << " m/s, c_T = " << r.c_T << " m/s (bridge), t_ref P " << r.t_ref_L
      << " s, S " << r.t_ref_T << " s\n";
  out << "  PM " << r.particles << " particles, " << r.pm_steps << " steps, " << r.pm_wall_s
      << " s;  FEM " << r.fem_dofs << " DoFs, " << r.fem_steps << " steps, " << r.fem_wall_s
      << " s\n";
  out << "  probe      depth[r0]  window[s]    P: t_pm       t_fem        S: t_pm       t_fem"
         "        L2 P     L2 S\n";
  for (const ProbeHistory& h : r.probes)
    out << "  " << std::left << std::setw(10) << h.name << std::right << std::setw(9)
        << h.depth / r0 << "  " << std::setw(11) << h.window_end << "  " << std::setw(11)
        << h.pm_P.arrival.time << "  " << std::setw(11) << h.fem_P.arrival.time << "  "
        << std::setw(11) << h.pm_S.arrival.time << "  " << std::setw(11) << h.fem_S.arrival.time
        << "  " << std::setw(7) << h.l2_L << "  " << std::setw(7) << (h.l2_T_valid ? h.l2_T : 0.0)
        << "\n";
  const int passed = print_checks(r.record, out);
  for (const std::string& s : r.record.limits)
    out << "  limit: " << s << "\n";
  for (const std::string& s : r.record.notes)
    out << "  note: " << s << "\n";
  return print_verdict(passed, r.record, opt.out_dir, out);
}

} // namespace

int run_validate_command(const std::vector<std::string>& args, std::ostream& out,
                         std::ostream& err) {
  try {
    if (args.empty())
      throw pm::UsageError("needs a workflow (waves, static or isotropy)");
    if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      out << kValidateUsage;
      return pm::kExitOk;
    }
    if (args[0] == "waves")
      return run_waves(args, out, err);
    if (args[0] == "static")
      return run_validate_static(args, out, err);
    if (args[0] == "isotropy")
      return run_validate_isotropy(args, out, err);
    throw pm::UsageError("unknown workflow '" + args[0] + "' (expected waves, static or isotropy)");
  } catch (const pm::UsageError&) {
    throw; // the caller points at `pmfrag validate --help`
  } catch (const pm::Error& e) {
    err << "pmfrag validate: " << e.kind() << ": " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    err << "pmfrag validate: internal error: " << e.what() << "\n";
    return pm::kExitInternal;
  }
}

} // namespace validation
