#include "bridge_cli.hpp"

#include "case_targets.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "bond_properties.hpp"
#include "calibration.hpp"
#include "forward_report.hpp"
#include "md_mapping.hpp"
#include "pm/errors.hpp"
#include "pm/run/option_values.hpp"
#include "sweep.hpp"

namespace bridge {
namespace {

using pm::UsageError; // a bad command line (exit code 1, like every subcommand)

class Options {
public:
  Options(const std::vector<std::string>& args, std::size_t first, std::set<std::string> allowed) {
    for (std::size_t i = first; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a.rfind("--", 0) != 0)
        throw UsageError("unexpected argument '" + a + "' (options are --key VALUE)");
      std::string key = a.substr(2), value;
      const auto eq = key.find('=');
      if (eq != std::string::npos && key.substr(0, eq) != "break") {
        value = key.substr(eq + 1);
        key = key.substr(0, eq);
      } else {
        if (i + 1 >= args.size())
          throw UsageError("option --" + key + " needs a value");
        value = args[++i];
      }
      if (!allowed.count(key))
        throw UsageError("unknown option '--" + key + "'");
      if (!values_.emplace(key, value).second)
        throw UsageError("option --" + key + " given twice");
    }
  }
  bool has(const std::string& k) const { return values_.count(k) > 0; }
  std::string str(const std::string& k, const std::string& def = "") const {
    auto it = values_.find(k);
    return it == values_.end() ? def : it->second;
  }
  std::string required(const std::string& k) const {
    if (!has(k))
      throw UsageError("missing required option --" + k);
    return str(k);
  }
  double number(const std::string& k) const { return parse_number(k, required(k)); }
  std::optional<double> maybe(const std::string& k) const {
    if (!has(k))
      return std::nullopt;
    return parse_number(k, str(k));
  }
  static double parse_number(const std::string& k, const std::string& v) {
    return pm::option_number("option --" + k, v);
  }
  static std::pair<int, int> parse_pq(const std::string& k, const std::string& v) {
    const auto comma = v.find(',');
    auto to_int = [&](const std::string& s) {
      std::size_t used = 0;
      int x = 0;
      try {
        x = std::stoi(s, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != s.size())
        throw UsageError("option --" + k + ": expected P,Q, got '" + v + "'");
      return x;
    };
    if (comma == std::string::npos)
      throw UsageError("option --" + k + ": expected P,Q, got '" + v + "'");
    return {to_int(v.substr(0, comma)), to_int(v.substr(comma + 1))};
  }

private:
  std::map<std::string, std::string> values_;
};

pm::LatticeKind lattice_of(const Options& o) {
  try {
    return pm::lattice_kind_from_string(o.required("lattice"));
  } catch (const UsageError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

void apply_break(const Options& o, pm::BondTypeSpec& b) {
  const std::string r = o.str("break", "peak");
  if (r == "peak") {
    b.rule = pm::BreakRule::PeakForce;
  } else if (r == "never") {
    b.rule = pm::BreakRule::Never;
  } else if (r.rfind("stretch=", 0) == 0) {
    b.rule = pm::BreakRule::CriticalStretch;
    b.critical_stretch = Options::parse_number("break", r.substr(8));
    if (!(b.critical_stretch > 0))
      throw UsageError("--break stretch=S needs S > 0");
  } else {
    throw UsageError("--break must be peak, stretch=S or never, got '" + r + "'");
  }
}

pm::ShellLawSpec shell_law(const Options& o, const std::string& pq_key, const std::string& k_key,
                           const std::string& G_key, std::pair<int, int> default_pq) {
  pm::ShellLawSpec s;
  const auto [p, q] = o.has(pq_key) ? Options::parse_pq(pq_key, o.str(pq_key)) : default_pq;
  s.p = p;
  s.q = q;
  if (o.has(k_key) == o.has(G_key))
    throw UsageError("give exactly one of --" + k_key + " and --" + G_key);
  if (o.has(k_key))
    s.k = o.number(k_key);
  else
    s.G = o.number(G_key);
  return s;
}

int forward(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.size() == 2 && args[1].rfind("--", 0) != 0)
    return forward_case(args[1], out, err);
  const Options o(args, 1,
                  {"lattice", "pq", "k", "G", "r0", "rho", "t", "next-pq", "next-k", "next-G",
                   "break", "compression", "safety", "name", "phase"});
  LatticeMaterial m;
  m.lattice = lattice_of(o);
  m.r0 = o.number("r0");
  m.density = o.number("rho");
  const bool two_d = pm::lattice_dim(m.lattice) == 2;
  if (two_d)
    m.thickness = o.maybe("t").value_or(m.r0);
  else if (o.has("t"))
    throw UsageError("--t (plate thickness) applies to hex2d only");
  m.bond.name = o.str("name", "rock-rock");
  m.bond.phase_a = m.bond.phase_b = o.str("phase", "rock");
  m.bond.nearest = shell_law(o, "pq", "k", "G", {7, 14});
  apply_break(o, m.bond);
  std::vector<std::string> notes;
  if (m.lattice == pm::LatticeKind::Bcc3D) {
    if (o.has("next-k") || o.has("next-G")) {
      m.bond.next =
          shell_law(o, "next-pq", "next-k", "next-G", {m.bond.nearest.p, m.bond.nearest.q});
    } else {
      // Default: k2 = (2/3) k1, the ratio that makes the cubic lattice isotropic.
      pm::ShellLawSpec next;
      const auto [p, q] = o.has("next-pq") ? Options::parse_pq("next-pq", o.str("next-pq"))
                                           : std::make_pair(m.bond.nearest.p, m.bond.nearest.q);
      next.p = p;
      next.q = q;
      const pm::PowerLaw k1 = pm::resolve_shell_law(m.bond.nearest, m.r0);
      next.k = 2.0 / 3.0 * k1.stiffness(m.r0);
      m.bond.next = next;
      notes.push_back("no --next-k given: k2 = (2/3) k1, the isotropic choice (Zener A = 1)");
    }
  } else if (o.has("next-pq") || o.has("next-k") || o.has("next-G")) {
    throw UsageError("--next-* options apply to bcc3d only");
  }
  ForwardReport r =
      forward_report(m, o.maybe("compression").value_or(0.1), o.maybe("safety").value_or(0.5));
  r.notes.insert(r.notes.begin(), notes.begin(), notes.end());
  print_forward_report(r, out);
  out << "\n# TOML fragment for the case file\n";
  write_bond_toml(m, out);
  return 0;
}

int inverse(const std::vector<std::string>& args, std::ostream& out) {
  const Options o(args, 1,
                  {"E", "sigma-t", "rho", "r0", "lattice", "pq", "p", "t", "nu", "next-ratio",
                   "next-pq", "name", "phase", "compression", "safety"});
  CalibrationTarget t;
  t.lattice = lattice_of(o);
  t.E = o.number("E");
  t.sigma_t = o.number("sigma-t");
  t.density = o.number("rho");
  t.r0 = o.number("r0");
  if (o.has("t"))
    t.thickness = o.number("t");
  if (o.has("pq") && o.has("p"))
    throw UsageError("give either --pq P,Q or --p P (closure q = 2p)");
  if (o.has("pq")) {
    std::tie(t.p, t.q) = Options::parse_pq("pq", o.str("pq"));
  } else if (o.has("p")) {
    const double p = o.number("p");
    if (p != std::floor(p))
      throw UsageError("--p must be an integer");
    t.p = int(p);
    t.q = 2 * t.p;
  }
  t.nu = o.maybe("nu");
  t.next_ratio = o.maybe("next-ratio");
  if (o.has("next-pq")) {
    const auto [p, q] = Options::parse_pq("next-pq", o.str("next-pq"));
    t.next_p = p;
    t.next_q = q;
  }
  t.name = o.str("name", t.name);
  t.phase = o.str("phase", t.phase);
  const Calibration c = calibrate(t);
  out << "pmfrag bridge inverse: four-condition calibration\n"
      << "  (1) equilibrium H = G r0^(q-p); (2) stiffness from E; (3) break rule from sigma_t;"
      << " (4) (p, q) = (" << t.p << ", " << t.q << ")"
      << (o.has("p") ? " by the closure q = 2p" : "") << "\n";
  for (const std::string& n : c.notes)
    out << "  - " << n << "\n";
  const ForwardReport r = forward_report(c.material, o.maybe("compression").value_or(0.1),
                                         o.maybe("safety").value_or(0.5));
  out << std::setprecision(12) << "\nCheck (forward of the result)\n"
      << "  E:       target " << t.E << " Pa, achieved " << young_modulus(c.material) << " Pa\n"
      << "  sigma_t: target " << t.sigma_t << " Pa, achieved " << r.strength->tensile_strength
      << " Pa\n"
      << "  density: " << c.material.density << " kg/m^3\n\n";
  print_forward_report(r, out);
  out << "\n# TOML fragment for the case file\n";
  write_bond_toml(c.material, out);
  return 0;
}

int md_map(const std::vector<std::string>& args, std::ostream& out) {
  const Options o(args, 1, {"epsilon", "sigma", "mass", "r0", "lattice", "next-ratio", "sigma-t"});
  LjModel md;
  md.epsilon = o.number("epsilon");
  md.sigma = o.number("sigma");
  md.mass = o.number("mass");
  const pm::LatticeKind lattice = lattice_of(o);
  const MdMapping map =
      map_lj_to_pm(md, lattice, o.number("r0"), o.maybe("next-ratio").value_or(2.0 / 3.0));
  LatticeMaterial pm_m = map.pm;
  out << std::setprecision(6) << "pmfrag bridge md-map: LJ 12-6 (eps = " << md.epsilon
      << " J, sigma = " << md.sigma << " m, mass = " << md.mass << " kg) -> (p, q) = (7, 13)\n"
      << "  MD spacing r_eq = 2^(1/6) sigma = " << map.md_spacing
      << " m; length scale s = r0/r_eq = " << map.scale
      << "\n  held fixed: density, strains, stresses (E, nu, sigma_t/E, wave speeds);"
      << " k x s, mass x s^3, energies x s^3, times x s\n";
  out << "  MD lattice: k = " << map.md_law.stiffness(map.md_spacing)
      << " N/m, E = " << young_modulus(map.md) << " Pa, density = " << map.md.density
      << " kg/m^3\n";
  if (o.has("sigma-t")) {
    const double s = critical_stretch_for_strength(pm_m, o.number("sigma-t"));
    pm_m.bond.rule = pm::BreakRule::CriticalStretch;
    pm_m.bond.critical_stretch = s;
    out << "  critical stretch for sigma_t = " << o.str("sigma-t") << " Pa: s = " << s << "\n";
  }
  out << "\n";
  print_forward_report(forward_report(pm_m), out);
  out << "\n# TOML fragment for the case file\n";
  write_bond_toml(pm_m, out);
  return 0;
}

int sweep(const std::vector<std::string>& args, std::ostream& out) {
  const Options o(args, 1, {"lattice", "out", "k", "r0", "rho"});
  if (lattice_of(o) != pm::LatticeKind::Hex2D)
    throw UsageError("sweep supports --lattice hex2d only");
  SweepOptions s;
  s.k = o.maybe("k").value_or(s.k);
  s.r0 = o.maybe("r0").value_or(s.r0);
  s.density = o.maybe("rho").value_or(s.density);
  if (!(s.k > 0 && s.r0 > 0 && s.density > 0))
    throw UsageError("--k, --r0 and --rho must be positive");
  if (o.has("out")) {
    std::ofstream f(o.str("out"));
    if (!f)
      throw std::runtime_error("cannot write " + o.str("out"));
    write_sweep_csv(s, f);
    if (!f)
      throw std::runtime_error("error writing " + o.str("out"));
    out << "wrote " << o.str("out") << "\n";
  } else {
    write_sweep_csv(s, out);
  }
  return 0;
}

} // namespace

std::string bridge_usage(const std::string& command) {
  // One block per command; `pmfrag bridge COMMAND --help` prints its own.
  static const std::pair<const char*, const char*> kCommands[] = {
      {"forward",
       "  pmfrag bridge forward --lattice hex2d|bcc3d|bcc3d_nearest --r0 R0 --rho RHO\n"
       "          (--k K | --G G) [--pq 7,14] [--t T (hex2d, default r0)] [--next-pq P,Q]\n"
       "          [--next-k K2 | --next-G G2] [--break peak|stretch=S|never]\n"
       "          [--compression C (0.1)] [--safety S (0.5)] [--name rock-rock] [--phase rock]\n"
       "  pmfrag bridge forward CASE.toml   (every bond type of a case file)\n"},
      {"inverse",
       "  pmfrag bridge inverse --lattice hex2d|bcc3d --E E --sigma-t S --rho RHO --r0 R0\n"
       "          [--pq 7,14 | --p P (q = 2p)] [--t T] [--nu NU | --next-ratio K2/K1 (bcc3d,\n"
       "          default nu = 1/4)] [--next-pq P,Q] [--name rock-rock] [--phase rock]\n"
       "          [--compression C (0.1)] [--safety S (0.5)]\n"},
      {"md-map",
       "  pmfrag bridge md-map --lattice hex2d|bcc3d --epsilon EPS --sigma SIGMA --mass M\n"
       "          --r0 R0 [--next-ratio R] [--sigma-t S]\n"},
      {"sweep",
       "  pmfrag bridge sweep --lattice hex2d [--out FILE.csv] [--k K] [--r0 R0] [--rho RHO]\n"},
  };
  std::string text = "options (SI units: m, kg/m^3, N/m, Pa; --key VALUE or --key=VALUE):\n";
  for (const auto& [name, usage] : kCommands)
    if (command.empty() || command == name)
      text += usage;
  return text;
}

int run_bridge_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (args.empty())
    throw UsageError("needs a command: forward, inverse, md-map or sweep");
  const std::string& cmd = args[0];
  try {
    if (cmd == "forward")
      return forward(args, out, err);
    if (cmd == "inverse")
      return inverse(args, out);
    if (cmd == "md-map")
      return md_map(args, out);
    if (cmd == "sweep")
      return sweep(args, out);
    if (cmd == "help" || cmd == "--help" || cmd == "-h") {
      out << bridge_usage();
      return 0;
    }
    throw UsageError("unknown command '" + cmd + "' (expected forward, inverse, md-map or sweep)");
  } catch (const pm::Error&) {
    throw;
  } catch (const std::invalid_argument& e) {
    // The bridge's physics rejects the values given (E <= 0, sigma_t above the ideal
    // strength, ...): the options parse but describe no lattice material (exit 2).
    throw pm::ModelError("pmfrag bridge " + cmd + ": " + e.what());
  } catch (const std::domain_error& e) {
    throw pm::ModelError("pmfrag bridge " + cmd + ": " + e.what());
  }
}

} // namespace bridge
