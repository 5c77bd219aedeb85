#include "validation/validate_static_cli.hpp"

#include "validation/validate_cli.hpp"

#include <iomanip>
#include <iostream>

#include "open/open_case.hpp"
#include "pm/errors.hpp"
#include "pm/run/option_values.hpp"
#include "validation/static_validation.hpp"

namespace validation {

const char* const kValidateStaticUsage =
    "usage: pmfrag validate static CASE.toml [--out DIR] [--strain EPS] [--boundary-layer L]\n"
    "                              [--l2-tolerance X] [--max-tolerance X]\n"
    "                              [--reaction-tolerance X] [--kt-tolerance X] [--threads N]\n"
    "                              [--mesh-size H] [--degree 1|2] [--fem-modulus-factor F]\n"
    "  PM against the FEM on the case's own specimen at small strain: the case's loads made\n"
    "  static (a velocity gives a displacement direction, a force its value) and scaled to\n"
    "  the nominal strain EPS; PM in static equilibrium (Newton on the bond laws), the FEM\n"
    "  (deal.II) on the same outline, phases and groups. Displacements at the particle sites\n"
    "  (relative L2 and max, all and beyond the boundary layer), every group's reactions,\n"
    "  the stress concentration of a plate with a central round hole against Howland's\n"
    "  finite-width formula; DIR/static_sites.csv, static_reactions.csv,\n"
    "  static_ligament.csv and DIR/summary.json for `pmfrag report` (doc/validation.md).\n"
    "  Exit 0 when every check passes, 8 when one fails. DIR defaults to NAME_static.\n"
    "  --strain EPS          nominal strain of the scaled loads (default 1e-4)\n"
    "  --boundary-layer L    [r0] sites nearer the boundary count only in 'all' (default 5)\n"
    "  --l2-tolerance X      relative L2 beyond the boundary layer (default 0.02)\n"
    "  --max-tolerance X     relative max beyond the boundary layer (default 0.05)\n"
    "  --reaction-tolerance X  per group and component, PM vs FEM (default 0.02)\n"
    "  --kt-tolerance X      K_tn vs Howland and PM vs FEM (default 0.03)\n"
    "  --mesh-size H         FEM element size [m] (default 2 r0)  --degree  FEM order (default 2)\n"
    "  --fem-modulus-factor F  multiply every FEM modulus by F: a deliberate mismatch\n";

namespace {

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  StaticValidationOptions opt;
  std::string case_path;
  bool out_given = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& { return pm::option_value(args, i); };
    if (a == "--help" || a == "-h") {
      out << kValidateStaticUsage;
      return pm::kExitOk;
    } else if (a == "--out") {
      opt.out_dir = value(), out_given = true;
    } else if (a == "--threads") {
      opt.threads = pm::option_thread_count(a, value());
    } else if (a == "--strain") {
      opt.strain = pm::option_positive(a, value());
    } else if (a == "--boundary-layer") {
      opt.boundary_layer_r0 = pm::option_number(a, value());
      if (!(opt.boundary_layer_r0 >= 0))
        throw pm::UsageError("--boundary-layer must be >= 0 (in r0)");
    } else if (a == "--l2-tolerance") {
      opt.l2_tolerance = pm::option_positive(a, value());
    } else if (a == "--max-tolerance") {
      opt.max_tolerance = pm::option_positive(a, value());
    } else if (a == "--reaction-tolerance") {
      opt.reaction_tolerance = pm::option_positive(a, value());
    } else if (a == "--kt-tolerance") {
      opt.kt_tolerance = pm::option_positive(a, value());
    } else if (a == "--mesh-size") {
      opt.fem_mesh_size = pm::option_positive(a, value());
    } else if (a == "--degree") {
      const double d = pm::option_number(a, value());
      if (d != 1 && d != 2)
        throw pm::UsageError("--degree must be 1 or 2");
      opt.fem_degree = static_cast<unsigned>(d);
    } else if (a == "--fem-modulus-factor") {
      opt.fem_modulus_factor = pm::option_positive(a, value());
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
    opt.out_dir = cf.name + "_static";
  const StaticValidationResult r = run_static_validation(cf, opt, err);
  const double r0 = cf.model.specimen.r0;
  out << std::setprecision(5) << "pmfrag validate static: case '" << cf.name << "' (" << cf.path
      << ")\n  strain " << opt.strain << " (load scale " << r.scale << "), boundary layer "
      << opt.boundary_layer_r0 << " r0\n  PM " << r.particles << " particles, Newton "
      << r.newton_iterations << " steps, " << r.pm_wall_s << " s;  FEM " << r.fem_dofs << " DoFs, "
      << r.fem_wall_s << " s;  total " << r.total_wall_s << " s\n";
  out << "  displacement PM vs FEM: all " << r.all.points << " sites L2 " << r.all.l2 << ", max "
      << r.all.max << ";  beyond the layer " << r.interior.points << " sites L2 " << r.interior.l2
      << ", max " << r.interior.max << "\n";
  const char* ax[3] = {"x", "y", "z"};
  for (const GroupReaction& g : r.reactions)
    for (int c = 0; c < r.dim; ++c)
      if (g.components[std::size_t(c)])
        out << "  " << (g.support ? "reaction " : "force    ") << g.group << " F" << ax[c]
            << ": PM " << g.pm[std::size_t(c)] << " N, FEM " << g.fem[std::size_t(c)] << " N\n";
  if (r.hole && r.hole->heywood)
    out << "  hole: d/W = " << r.hole->d / r.hole->W << " (a = " << r.hole->a / r0
        << " r0), K_tn PM " << r.hole->kt_pm << ", FEM " << r.hole->kt_fem << ", Heywood "
        << r.hole->kt_heywood << ", Howland " << r.hole->kt_howland << "\n";
  else if (r.hole)
    out << "  hole: no finite-width comparison: " << r.hole->reason << "\n";
  const int passed = print_checks(r.record, out);
  return print_verdict(passed, r.record, opt.out_dir, out);
}

} // namespace

int run_validate_static(const std::vector<std::string>& args, std::ostream& out,
                        std::ostream& err) {
  return run(args, out, err); // usage errors go up: the caller points at this --help
}

} // namespace validation
