// The bridge: forward (continuum constants of a lattice material, from parameters or every
// bond type of a case) and inverse (the four-condition calibration), as dicts holding the
// figures `pmfrag bridge forward|inverse` prints, plus that text itself under "report".
#include <cmath>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "bridge/calibration.hpp"
#include "bridge/case_targets.hpp"
#include "bridge/forward_report.hpp"
#include "pm/errors.hpp"

namespace pmpy {
namespace {

const char* rule_label(pm::BreakRule r) {
  return r == pm::BreakRule::PeakForce ? "peak" : r == pm::BreakRule::Never ? "never" : "stretch";
}

py::list vec(const Eigen::Vector3d& v) {
  py::list l;
  for (int c = 0; c < 3; ++c)
    l.append(v[c]);
  return l;
}

// The bridge's physics reports a value it cannot use as std::invalid_argument or
// std::domain_error; the CLI turns them into a model error with this prefix (exit 2).
template <class F> auto as_model_error(const std::string& command, F&& f) {
  try {
    return f();
  } catch (const pm::Error&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw pm::ModelError("pmfrag bridge " + command + ": " + e.what());
  } catch (const std::domain_error& e) {
    throw pm::ModelError("pmfrag bridge " + command + ": " + e.what());
  }
}

py::dict report_to_dict(const bridge::ForwardReport& r) {
  const bridge::LatticeMaterial& m = r.material;
  py::dict d;
  py::dict mat;
  mat["lattice"] = pm::to_string(m.lattice);
  mat["r0"] = m.r0;
  mat["thickness"] = m.thickness;
  mat["density"] = m.density;
  mat["name"] = m.bond.name;
  mat["phases"] = py::make_tuple(m.bond.phase_a, m.bond.phase_b);
  mat["rule"] = rule_label(m.bond.rule);
  mat["critical_stretch"] = m.bond.critical_stretch;
  d["material"] = mat;

  py::list shells;
  for (const bridge::BondProperties& b : r.shells) {
    py::dict s;
    s["p"] = b.p;
    s["q"] = b.q;
    s["G"] = b.G;
    s["H"] = b.H;
    s["rest_length"] = b.rest_length;
    s["k"] = b.k;
    s["peak_distance"] = b.peak_distance;
    s["peak_strain"] = b.peak_strain;
    s["peak_force"] = b.peak_force;
    s["peak_force_over_k_r0"] = b.peak_force / (b.k * b.rest_length);
    s["well_depth"] = b.well_depth;
    s["break_length"] = b.break_length;
    s["break_stretch"] = b.break_stretch;
    s["break_energy"] = b.break_energy;
    s["compression_stiffening"] = b.compression_stiffening;
    shells.append(s);
  }
  d["shells"] = shells;
  d["C"] = Eigen::MatrixXd(r.C);
  if (r.plate) {
    const bridge::PlateConstants& c = *r.plate;
    py::dict p;
    p["lambda"] = c.lambda;
    p["mu"] = c.mu;
    p["E"] = c.E;
    p["nu"] = c.nu;
    p["bulk"] = c.bulk;
    p["E_plane_strain"] = c.E_plane_strain;
    p["nu_plane_strain"] = c.nu_plane_strain;
    p["bulk_plane_strain"] = c.bulk_plane_strain;
    p["anisotropy"] = c.anisotropy;
    d["plate"] = p;
  } else {
    d["plate"] = py::none();
  }
  if (r.cubic) {
    const bridge::CubicConstants& c = *r.cubic;
    py::dict p;
    p["C11"] = c.C11;
    p["C12"] = c.C12;
    p["C44"] = c.C44;
    p["shear_prime"] = c.shear_prime;
    p["zener"] = c.zener;
    p["bulk"] = c.bulk;
    p["E100"] = c.E100;
    p["nu100"] = c.nu100;
    p["E110"] = c.E110;
    p["E111"] = c.E111;
    p["shear_voigt"] = c.shear_voigt;
    p["shear_reuss"] = c.shear_reuss;
    p["E_hill"] = c.E_hill;
    p["nu_hill"] = c.nu_hill;
    p["stable"] = c.stable;
    p["stability"] = c.stability;
    d["cubic"] = p;
  } else {
    d["cubic"] = py::none();
  }
  // The headline E and nu (hex2d plane stress, bcc along [100]); None if unstable.
  try {
    d["E"] = bridge::young_modulus(m);
    d["nu"] = bridge::poisson_ratio(m);
  } catch (const std::exception&) {
    d["E"] = py::none();
    d["nu"] = py::none();
  }
  py::list waves;
  for (const bridge::WaveSpeeds& w : r.waves) {
    py::dict s;
    s["direction"] = vec(w.direction);
    s["longitudinal"] = w.longitudinal;
    s["transverse_fast"] = w.transverse_fast;
    s["transverse_slow"] = w.transverse_slow;
    waves.append(s);
  }
  d["waves"] = waves;
  if (r.strength) {
    py::dict s;
    py::list dirs;
    for (const bridge::DirectionalStrength& x : r.strength->directions) {
      py::dict e;
      e["label"] = x.label;
      e["direction"] = vec(x.direction);
      e["stress"] = x.stress;
      e["true_stress"] = x.true_stress;
      e["strain"] = x.strain;
      e["lateral_strain"] = x.lateral_strain;
      e["limiting_shell"] = x.limiting_shell;
      e["limited_by_peak"] = x.limited_by_peak;
      e["bond_stretch"] = x.bond_stretch;
      dirs.append(e);
    }
    s["directions"] = dirs;
    s["tensile_strength"] = r.strength->tensile_strength;
    s["weakest"] = r.strength->weakest;
    d["strength"] = s;
    d["sigma_t"] = r.strength->tensile_strength;
  } else {
    d["strength"] = py::none();
    d["sigma_t"] = py::none();
  }
  py::list fracture;
  for (const bridge::FractureEnergy& f : r.fracture) {
    py::dict s;
    s["label"] = f.label;
    s["normal"] = vec(f.normal);
    s["bond_density"] = f.bond_density;
    s["energy"] = f.energy;
    fracture.append(s);
  }
  d["fracture"] = fracture;
  py::dict st;
  st["mass"] = r.step.mass;
  st["max_compression"] = r.step.max_compression;
  st["safety"] = r.step.safety;
  st["omega_gershgorin"] = r.step.omega_gershgorin;
  st["bound"] = r.step.bound;
  st["dt"] = r.step.dt;
  st["omega_exact"] = r.step.omega_exact;
  st["exact_bound"] = r.step.exact_bound;
  st["margin"] = r.step.exact_bound / r.step.dt;
  d["stable_step"] = st;
  d["notes"] = r.notes;
  return d;
}

std::string bond_toml(const bridge::LatticeMaterial& m) {
  std::ostringstream s;
  bridge::write_bond_toml(m, s);
  return s.str();
}

std::pair<int, int> pq_of(py::handle pq, const std::string& what) {
  try {
    auto t = pq.cast<std::pair<int, int>>();
    return t;
  } catch (const py::cast_error&) {
    throw pm::UsageError(what + ": expected a pair of integers (p, q), got " +
                         py::repr(pq).cast<std::string>());
  }
}

pm::ShellLawSpec shell_law(std::pair<int, int> pq, std::optional<double> k, std::optional<double> G,
                           const std::string& k_name, const std::string& G_name) {
  if (k.has_value() == G.has_value())
    throw pm::UsageError("give exactly one of " + k_name + " and " + G_name);
  pm::ShellLawSpec s;
  s.p = pq.first;
  s.q = pq.second;
  s.k = k;
  s.G = G;
  return s;
}

void apply_rule(pm::BondTypeSpec& b, const std::string& rule, std::optional<double> s) {
  if (rule == "peak") {
    b.rule = pm::BreakRule::PeakForce;
  } else if (rule == "never") {
    b.rule = pm::BreakRule::Never;
  } else if (rule == "stretch") {
    if (!s || !(*s > 0))
      throw pm::UsageError("rule = 'stretch' needs critical_stretch > 0");
    b.rule = pm::BreakRule::CriticalStretch;
    b.critical_stretch = *s;
    return;
  } else {
    throw pm::UsageError("rule must be 'peak', 'stretch' or 'never', got '" + rule + "'");
  }
  if (s)
    throw pm::UsageError("critical_stretch applies to rule = 'stretch' only");
}

py::dict forward_params(const std::string& lattice, double r0, double rho, std::optional<double> k,
                        std::optional<double> G, py::handle pq, std::optional<double> t,
                        py::handle next_pq, std::optional<double> next_k,
                        std::optional<double> next_G, const std::string& rule,
                        std::optional<double> critical_stretch, double compression, double safety,
                        const std::string& name, const std::string& phase) {
  bridge::LatticeMaterial m;
  try {
    m.lattice = pm::lattice_kind_from_string(lattice);
  } catch (const std::invalid_argument& e) {
    throw pm::UsageError(e.what());
  }
  m.r0 = r0;
  m.density = rho;
  const bool two_d = pm::lattice_dim(m.lattice) == 2;
  if (two_d)
    m.thickness = t.value_or(r0);
  else if (t)
    throw pm::UsageError("t (plate thickness) applies to hex2d only");
  m.bond.name = name;
  m.bond.phase_a = m.bond.phase_b = phase;
  m.bond.nearest = shell_law(pq_of(pq, "pq"), k, G, "k", "G");
  apply_rule(m.bond, rule, critical_stretch);
  std::vector<std::string> notes;
  if (m.lattice == pm::LatticeKind::Bcc3D) {
    const std::pair<int, int> npq = next_pq.is_none()
                                        ? std::make_pair(m.bond.nearest.p, m.bond.nearest.q)
                                        : pq_of(next_pq, "next_pq");
    if (next_k || next_G) {
      m.bond.next = shell_law(npq, next_k, next_G, "next_k", "next_G");
    } else {
      // As the CLI: k2 = (2/3) k1, the ratio that makes the cubic lattice isotropic.
      pm::ShellLawSpec next;
      next.p = npq.first;
      next.q = npq.second;
      next.k = as_model_error("forward", [&] {
        return 2.0 / 3.0 * pm::resolve_shell_law(m.bond.nearest, m.r0).stiffness(m.r0);
      });
      m.bond.next = next;
      notes.push_back("no --next-k given: k2 = (2/3) k1, the isotropic choice (Zener A = 1)");
    }
  } else if (!next_pq.is_none() || next_k || next_G) {
    throw pm::UsageError("next_pq, next_k and next_G apply to bcc3d only");
  }
  return as_model_error("forward", [&] {
    bridge::ForwardReport r = bridge::forward_report(m, compression, safety);
    r.notes.insert(r.notes.begin(), notes.begin(), notes.end());
    py::dict d = report_to_dict(r);
    std::ostringstream text;
    bridge::print_forward_report(r, text);
    text << "\n# TOML fragment for the case file\n";
    bridge::write_bond_toml(m, text);
    d["bond_toml"] = bond_toml(m);
    d["report"] = text.str();
    return d;
  });
}

py::dict forward_case(const Case& c) {
  const pm::CaseFile& cf = c.file;
  std::map<std::string, double> rho;
  for (const pm::PhaseSpec& p : cf.model.phases)
    rho[p.name] = p.density;
  py::dict out;
  for (const pm::BondTypeSpec& b : cf.model.bond_types) {
    // As bridge::forward_case: the case's lattice, r0, thickness; the mean density.
    bridge::LatticeMaterial m;
    m.lattice = cf.model.specimen.lattice;
    m.r0 = cf.model.specimen.r0;
    m.thickness = cf.model.specimen.thickness;
    m.density = 0.5 * (rho.at(b.phase_a) + rho.at(b.phase_b));
    m.bond = b;
    out[py::str(b.name)] = as_model_error("forward", [&] {
      const bridge::ForwardReport r =
          bridge::forward_report(m, cf.time_step.max_compression, cf.time_step.safety);
      py::dict d = report_to_dict(r);
      std::ostringstream text;
      bridge::print_forward_report(r, text);
      d["bond_toml"] = bond_toml(m);
      d["report"] = text.str();
      return d;
    });
  }
  return out;
}

py::dict inverse(const std::string& lattice, double E, double sigma_t, double rho, double r0,
                 py::handle pq, std::optional<int> p, std::optional<double> t,
                 std::optional<double> nu, std::optional<double> next_ratio, py::handle next_pq,
                 double compression, double safety, const std::string& name,
                 const std::string& phase) {
  bridge::CalibrationTarget target;
  try {
    target.lattice = pm::lattice_kind_from_string(lattice);
  } catch (const std::invalid_argument& e) {
    throw pm::UsageError(e.what());
  }
  target.E = E;
  target.sigma_t = sigma_t;
  target.density = rho;
  target.r0 = r0;
  if (t)
    target.thickness = *t;
  if (!pq.is_none() && p)
    throw pm::UsageError("give either pq=(P, Q) or p=P (closure q = 2p)");
  if (!pq.is_none()) {
    std::tie(target.p, target.q) = pq_of(pq, "pq");
  } else if (p) {
    target.p = *p;
    target.q = 2 * *p;
  }
  target.nu = nu;
  target.next_ratio = next_ratio;
  if (!next_pq.is_none()) {
    const auto [np, nq] = pq_of(next_pq, "next_pq");
    target.next_p = np;
    target.next_q = nq;
  }
  target.name = name;
  target.phase = phase;
  return as_model_error("inverse", [&] {
    const bridge::Calibration c = bridge::calibrate(target);
    const bridge::ForwardReport r = bridge::forward_report(c.material, compression, safety);
    py::dict d;
    d["k"] = c.k;
    d["k_next"] = c.k_next;
    d["ideal_strength"] = c.ideal_strength;
    d["rule"] = rule_label(c.material.bond.rule);
    d["critical_stretch"] = c.material.bond.rule == pm::BreakRule::CriticalStretch
                                ? py::object(py::float_(c.material.bond.critical_stretch))
                                : py::object(py::none());
    d["p"] = target.p;
    d["q"] = target.q;
    d["notes"] = c.notes;
    const double E_achieved = bridge::young_modulus(c.material);
    d["E"] = E_achieved;
    d["sigma_t"] = r.strength->tensile_strength;
    py::dict tgt;
    tgt["E"] = E;
    tgt["sigma_t"] = sigma_t;
    tgt["density"] = rho;
    tgt["r0"] = r0;
    d["target"] = tgt;
    d["forward"] = report_to_dict(r);
    d["bond_toml"] = bond_toml(c.material);
    // The text `pmfrag bridge inverse` prints.
    std::ostringstream out;
    out << "pmfrag bridge inverse: four-condition calibration\n"
        << "  (1) equilibrium H = G r0^(q-p); (2) stiffness from E; (3) break rule from sigma_t;"
        << " (4) (p, q) = (" << target.p << ", " << target.q << ")"
        << (p ? " by the closure q = 2p" : "") << "\n";
    for (const std::string& n : c.notes)
      out << "  - " << n << "\n";
    out << std::setprecision(12) << "\nCheck (forward of the result)\n"
        << "  E:       target " << E << " Pa, achieved " << E_achieved << " Pa\n"
        << "  sigma_t: target " << sigma_t << " Pa, achieved " << r.strength->tensile_strength
        << " Pa\n"
        << "  density: " << c.material.density << " kg/m^3\n\n";
    bridge::print_forward_report(r, out);
    out << "\n# TOML fragment for the case file\n";
    bridge::write_bond_toml(c.material, out);
    d["report"] = out.str();
    return d;
  });
}

} // namespace

void bind_bridge(py::module_& m) {
  using py::arg;
  m.def("_bridge_forward", &forward_params, py::kw_only(), arg("lattice"), arg("r0"), arg("rho"),
        arg("k") = py::none(), arg("G") = py::none(), arg("pq") = py::make_tuple(7, 14),
        arg("t") = py::none(), arg("next_pq") = py::none(), arg("next_k") = py::none(),
        arg("next_G") = py::none(), arg("rule") = "peak", arg("critical_stretch") = py::none(),
        arg("compression") = 0.1, arg("safety") = 0.5, arg("name") = "rock-rock",
        arg("phase") = "rock");
  m.def("_bridge_forward_case", &forward_case, arg("case"));
  m.def("bridge_inverse", &inverse, py::kw_only(), arg("lattice"), arg("E"), arg("sigma_t"),
        arg("rho"), arg("r0"), arg("pq") = py::none(), arg("p") = py::none(), arg("t") = py::none(),
        arg("nu") = py::none(), arg("next_ratio") = py::none(), arg("next_pq") = py::none(),
        arg("compression") = 0.1, arg("safety") = 0.5, arg("name") = "rock-rock",
        arg("phase") = "rock",
        "Four-condition calibration (`pmfrag bridge inverse`): k, k_next, the break rule and "
        "critical stretch for a target E and sigma_t, the achieved E and sigma_t, the forward "
        "report of the result ('forward'), the [[bond]] TOML ('bond_toml') and the CLI's text "
        "('report').");
}

} // namespace pmpy
