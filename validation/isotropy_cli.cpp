#include "validation/isotropy_cli.hpp"

#include <cmath>
#include <iomanip>

#include "open/open_case.hpp"
#include "pm/errors.hpp"
#include "pm/run/option_values.hpp"
#include "validation/network_isotropy.hpp"

namespace validation {

const char* const kValidateIsotropyUsage =
    "usage: pmfrag validate isotropy CASE.toml [--seeds N] [--radius R] [--strain EPS]\n"
    "                                [--tolerance X]\n"
    "  Elastic isotropy of the case's base-phase material: a disc (2-D) or ball (3-D) of\n"
    "  radius R r0 cut from its lattice or network, its outer 2 r0 moved affinely for each\n"
    "  unit strain, solved to static equilibrium with the real bond laws; stress (virial)\n"
    "  and strain (least-squares fit) measured in the inner half, so C, and Young's modulus\n"
    "  along six directions (2-D every 30 degrees, 3-D the icosahedron's six axes), nu, and\n"
    "  the network's affine estimate (an upper bound) beside them (doc/validation.md).\n"
    "  Random networks: seeds SEED .. SEED + N - 1 of the case's [lattice] seed; the check is\n"
    "  the spread max |E - mean| / mean of the seed-averaged E over the six directions.\n"
    "  Exit 0 when it is within the tolerance, 8 when not.\n"
    "  --seeds N       network seeds (default 4; regular lattices: 1)\n"
    "  --radius R      specimen radius [r0] (default 30 in 2-D, 10 in 3-D)\n"
    "  --strain EPS    strain of each unit loading (default 1e-4)\n"
    "  --tolerance X   on the directional spread (default 0.02)\n";

int run_validate_isotropy(const std::vector<std::string>& args, std::ostream& out, std::ostream&) {
  std::string case_path;
  int seeds = 4;
  double radius = 0, strain = 1e-4, tolerance = 0.02;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& { return pm::option_value(args, i); };
    if (a == "--help" || a == "-h") {
      out << kValidateIsotropyUsage;
      return pm::kExitOk;
    } else if (a == "--seeds") {
      seeds = int(pm::option_count(a, value(), 1000));
      if (seeds < 1)
        throw pm::UsageError("--seeds must be at least 1");
    } else if (a == "--radius") {
      radius = pm::option_positive(a, value());
    } else if (a == "--strain") {
      strain = pm::option_positive(a, value());
    } else if (a == "--tolerance") {
      tolerance = pm::option_positive(a, value());
    } else if (!a.empty() && a[0] == '-') {
      throw pm::UsageError("unknown option '" + a + "'");
    } else if (case_path.empty()) {
      case_path = a;
    } else {
      throw pm::UsageError("one case file only ('" + a + "' is a second)");
    }
  }
  if (case_path.empty())
    throw pm::UsageError("needs a case file");
  const pm::CaseFile cf = pm::open_case_file(case_path);
  const pm::SpecimenSpec& sp = cf.model.specimen;
  const int dim = pm::lattice_dim(sp.lattice);
  const bool network = pm::is_random_network(sp.lattice);
  if (!network)
    seeds = 1;
  IsotropySpecimen spec;
  spec.spec = cf.model;
  spec.radius_r0 = radius > 0 ? radius : (dim == 2 ? 30 : 10);
  spec.strain = strain;

  out << std::setprecision(4) << "pmfrag validate isotropy: case '" << cf.name << "' (" << cf.path
      << "), lattice " << pm::to_string(sp.lattice) << ", phase '" << sp.base_phase
      << "'\n  specimen: " << (dim == 2 ? "disc" : "ball") << " of radius " << spec.radius_r0
      << " r0, outer " << spec.shell_r0 << " r0 prescribed, window " << spec.window << " R, strain "
      << strain << "\n";
  const std::vector<Eigen::Vector3d> dirs = bridge::loading_directions(dim);
  out << "  seed   particles   E along the six directions [GPa]";
  out << std::string(std::max(0, 6 * 9 - 36), ' ') << "spread   nu      affine E  E/affine\n";
  std::vector<double> mean_E(dirs.size(), 0.0);
  double nu_sum = 0, nu_sq = 0, ratio_sum = 0;
  for (int k = 0; k < seeds; ++k) {
    if (network)
      spec.spec.specimen.network.seed = sp.network.seed + std::uint64_t(k);
    const IsotropyResult r = measure_isotropy(spec);
    out << "  " << std::setw(5) << (network ? std::to_string(spec.spec.specimen.network.seed) : "-")
        << std::setw(11) << r.particles << "  ";
    for (std::size_t d = 0; d < dirs.size(); ++d) {
      out << std::setw(9) << r.E[d] / 1e9;
      mean_E[d] += r.E[d] / seeds;
    }
    out << std::setw(8) << 100 * r.E_spread << "%" << std::setw(8) << r.nu << std::setw(10)
        << r.affine.E_mean / 1e9 << std::setw(9) << r.E_mean / r.affine.E_mean << "\n";
    nu_sum += r.nu;
    nu_sq += r.nu * r.nu;
    ratio_sum += r.E_mean / r.affine.E_mean;
  }
  double mean = 0, spread = 0;
  for (double e : mean_E)
    mean += e / double(mean_E.size());
  for (double e : mean_E)
    spread = std::max(spread, std::abs(e - mean) / mean);
  const double nu_mean = nu_sum / seeds;
  const double nu_sd =
      seeds > 1 ? std::sqrt(std::max(0.0, (nu_sq - seeds * nu_mean * nu_mean) / (seeds - 1))) : 0.0;
  out << "  mean " << std::setw(13) << ""
      << "";
  for (double e : mean_E)
    out << std::setw(9) << e / 1e9;
  out << std::setw(8) << 100 * spread << "%\n";
  out << "  E (mean of directions and seeds) = " << mean / 1e9 << " GPa, " << ratio_sum / seeds
      << " of the affine estimate; nu = " << nu_mean;
  if (seeds > 1)
    out << " +- " << nu_sd << " (seed-to-seed sd)";
  out << "\n";
  const bool pass = spread <= tolerance;
  out << (pass ? "PASS" : "FAIL") << ": directional spread of E " << 100 * spread << " % "
      << (pass ? "<=" : ">") << " " << 100 * tolerance << " %\n";
  return pass ? pm::kExitOk : pm::kExitChecksFailed;
}

} // namespace validation
