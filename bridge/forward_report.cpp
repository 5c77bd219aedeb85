#include "forward_report.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "cauchy_born.hpp"

namespace bridge {

ForwardReport forward_report(const LatticeMaterial& m, double max_compression, double safety) {
  ForwardReport r;
  r.material = m;
  for (const ShellLaw& s : resolve_shells(m))
    r.shells.push_back(bond_properties(s));
  r.C = elastic_stiffness(m);
  const double rho = m.density;
  bool stable = true;
  if (pm::lattice_dim(m.lattice) == 2) {
    r.plate = plate_constants(r.C);
    r.waves.push_back(wave_speeds(r.C, rho, {1, 0, 0}));
    r.waves.push_back(wave_speeds(r.C, rho, {0, 1, 0}));
  } else {
    r.cubic = cubic_constants(r.C);
    stable = r.cubic->stable;
    r.waves.push_back(wave_speeds(r.C, rho, {1, 0, 0}));
    r.waves.push_back(wave_speeds(r.C, rho, {1, 1, 0}));
    r.waves.push_back(wave_speeds(r.C, rho, {1, 1, 1}));
    if (!stable)
      r.notes.push_back("UNSTABLE lattice (Born criteria), " + r.cubic->stability +
                        ". Use bcc3d (nearest + next-nearest shells) for any real run.");
  }
  if (stable) {
    r.strength = tensile_strength(m);
    const double E = young_modulus(m);
    const double ratio = r.strength->tensile_strength / E;
    std::ostringstream s;
    s << std::setprecision(3) << "sigma_t / E = " << ratio;
    if (m.bond.rule == pm::BreakRule::PeakForce) {
      s << " with break at the force peak: this ideal-lattice strength is far above rock "
           "(1e-4 .. 1e-3); realistic strengths need a critical stretch well below the peak "
           "strain (use inverse --sigma-t to find it)";
    } else if (m.bond.rule == pm::BreakRule::CriticalStretch) {
      bool beyond = false;
      for (const BondProperties& b : r.shells)
        beyond = beyond || m.bond.critical_stretch >= b.peak_strain;
      if (beyond)
        s << "; the critical stretch is at or beyond a shell's peak strain, so that shell "
             "softens (peak force) before it breaks and the peak limits the strength";
    }
    r.notes.push_back(s.str());
  }
  r.fracture = fracture_energies(m);
  r.step = stable_step(m, max_compression, safety);
  return r;
}

double young_modulus(const LatticeMaterial& m) {
  const Eigen::MatrixXd C = elastic_stiffness(m);
  if (pm::lattice_dim(m.lattice) == 2)
    return plate_constants(C).E;
  const CubicConstants c = cubic_constants(C);
  if (!c.stable)
    throw std::invalid_argument("Young's modulus of an unstable lattice: " + c.stability);
  return c.E100;
}

double poisson_ratio(const LatticeMaterial& m) {
  const Eigen::MatrixXd C = elastic_stiffness(m);
  if (pm::lattice_dim(m.lattice) == 2)
    return plate_constants(C).nu;
  const CubicConstants c = cubic_constants(C);
  if (!c.stable)
    throw std::invalid_argument("Poisson's ratio of an unstable lattice: " + c.stability);
  return c.nu100;
}

namespace {

void row(std::ostream& out, const std::string& name, double value, const std::string& unit) {
  out << "  " << std::left << std::setw(44) << name << std::right << std::setw(14)
      << std::setprecision(6) << value << "  " << unit << "\n";
}

const char* rule_name(pm::BreakRule r) {
  switch (r) {
  case pm::BreakRule::PeakForce:
    return "peak";
  case pm::BreakRule::CriticalStretch:
    return "stretch";
  case pm::BreakRule::Never:
    return "never";
  }
  return "?";
}

} // namespace

void print_forward_report(const ForwardReport& r, std::ostream& out) {
  const LatticeMaterial& m = r.material;
  const bool two_d = pm::lattice_dim(m.lattice) == 2;
  out << "pmfrag bridge forward: lattice " << pm::to_string(m.lattice) << ", r0 = " << m.r0
      << " m, density = " << m.density << " kg/m^3";
  if (two_d)
    out << ", thickness t = " << m.thickness << " m";
  out << ", break rule " << rule_name(m.bond.rule);
  if (m.bond.rule == pm::BreakRule::CriticalStretch)
    out << " (s = " << m.bond.critical_stretch << ")";
  out << "\n\nBonds\n";
  for (std::size_t s = 0; s < r.shells.size(); ++s) {
    const BondProperties& b = r.shells[s];
    out << " shell " << s << (s == 0 ? " (nearest)" : " (next-nearest)") << ": (p, q) = (" << b.p
        << ", " << b.q << ")\n";
    row(out, "rest length", b.rest_length, "m");
    row(out, "G", b.G, "N m^p");
    row(out, "H = G r^(q-p)", b.H, "N m^q");
    row(out, "stiffness k = (q-p) G / r^(p+1)", b.k, "N/m");
    row(out, "peak distance r_m", b.peak_distance, "m");
    row(out, "strain at peak force", b.peak_strain, "-");
    row(out, "peak force F_max", b.peak_force, "N");
    row(out, "F_max / (k r0)", b.peak_force / (b.k * b.rest_length), "-");
    row(out, "well depth U0", b.well_depth, "J");
    row(out, "break length", b.break_length, "m");
    row(out, "energy to separate one bond", b.break_energy, "J");
    row(out, "k(0.9 r) / k", b.compression_stiffening, "-");
  }
  out << "\nElastic constants (Cauchy-Born)\n";
  if (r.plate) {
    const PlateConstants& c = *r.plate;
    row(out, "lambda (3-D reading, per thickness)", c.lambda, "Pa");
    row(out, "mu", c.mu, "Pa");
    row(out, "lambda t = mu t (2-D, per unit width)", c.mu * m.thickness, "N/m");
    row(out, "E (plane stress)", c.E, "Pa");
    row(out, "nu (plane stress)", c.nu, "-");
    row(out, "shear modulus G = mu", c.mu, "Pa");
    row(out, "in-plane bulk modulus K = lambda + mu", c.bulk, "Pa");
    row(out, "E (plane-strain reading)", c.E_plane_strain, "Pa");
    row(out, "nu (plane-strain reading)", c.nu_plane_strain, "-");
    row(out, "K (plane-strain reading)", c.bulk_plane_strain, "Pa");
  }
  if (r.cubic) {
    const CubicConstants& c = *r.cubic;
    row(out, "C11", c.C11, "Pa");
    row(out, "C12", c.C12, "Pa");
    row(out, "C44", c.C44, "Pa");
    row(out, "C' = (C11 - C12)/2", c.shear_prime, "Pa");
    row(out, "Zener anisotropy 2 C44 / (C11 - C12)", c.zener, "-");
    row(out, "bulk modulus K", c.bulk, "Pa");
    row(out, "E [100]", c.E100, "Pa");
    row(out, "nu [100]", c.nu100, "-");
    if (c.stable) {
      row(out, "E [110]", c.E110, "Pa");
      row(out, "E [111]", c.E111, "Pa");
      row(out, "shear modulus, Voigt average", c.shear_voigt, "Pa");
      row(out, "shear modulus, Reuss average", c.shear_reuss, "Pa");
      row(out, "E, Hill average", c.E_hill, "Pa");
      row(out, "nu, Hill average", c.nu_hill, "-");
    }
    out << "  Born stability: " << c.stability << "\n";
  }
  out << "\nWave speeds (long wavelength)\n";
  for (const WaveSpeeds& w : r.waves) {
    std::ostringstream d;
    d << "(" << w.direction[0] << ", " << w.direction[1] << ", " << w.direction[2] << ")";
    out << "  along " << std::left << std::setw(26) << d.str() << std::right
        << " c_L = " << std::setprecision(6) << w.longitudinal
        << " m/s, c_T = " << w.transverse_fast;
    if (!two_d)
      out << " / " << w.transverse_slow;
    out << " m/s\n";
  }
  if (r.strength) {
    out << "\nTensile strength (Cauchy-Born, uniaxial stress, first bond at min(break, r_m))\n";
    for (const DirectionalStrength& d : r.strength->directions) {
      out << "  " << d.label << ": sigma = " << std::setprecision(6) << d.stress << " Pa (true "
          << d.true_stress << " Pa) at strain " << d.strain << ", lateral " << d.lateral_strain
          << "; limited by shell " << d.limiting_shell
          << (d.limited_by_peak ? " reaching the force peak" : " reaching its break length")
          << "\n";
    }
    row(out, "tensile strength (weakest direction)", r.strength->tensile_strength, "Pa");
  }
  out << "\nFracture energy (straight crack, bonds separated to their break length)\n";
  for (const FractureEnergy& f : r.fracture)
    out << "  " << std::left << std::setw(30) << f.label << std::right
        << " Gamma = " << std::setprecision(6) << f.energy << " J/m^2 (" << f.bond_density
        << (two_d ? " bonds/m)" : " bonds/m^2)") << "\n";
  out << "\nStable time step (velocity Verlet)\n";
  row(out, "particle mass", r.step.mass, "kg");
  row(out, "max compression (k at (1 - c) r)", r.step.max_compression, "-");
  row(out, "omega_max, Gershgorin 2 sum k / m", r.step.omega_gershgorin, "rad/s");
  row(out, "bound 2 / omega_max (as pm)", r.step.bound, "s");
  row(out, "safety factor", r.step.safety, "-");
  row(out, "dt = safety * bound", r.step.dt, "s");
  row(out, "omega_max, exact lattice maximum", r.step.omega_exact, "rad/s");
  row(out, "exact bound 2 / omega_exact", r.step.exact_bound, "s");
  row(out, "margin: exact bound / dt", r.step.exact_bound / r.step.dt, "-");
  if (!r.notes.empty()) {
    out << "\nNotes\n";
    for (const std::string& n : r.notes)
      out << "  - " << n << "\n";
  }
}

void write_bond_toml(const LatticeMaterial& m, std::ostream& out) {
  const std::vector<ShellLaw> shells = resolve_shells(m);
  const pm::BondTypeSpec& b = m.bond;
  const auto old = out.precision(12);
  auto law = [&](const pm::ShellLawSpec& s, const ShellLaw& sl) {
    out << "p = " << s.p << "\nq = " << s.q << "\n";
    out << "k = " << sl.law.stiffness(sl.rest_length) << "          # N/m\n";
  };
  out << "[[bond]]\nname = \"" << b.name << "\"\nphases = [\"" << b.phase_a << "\", \"" << b.phase_b
      << "\"]\n";
  law(b.nearest, shells[0]);
  out << "break = \"" << rule_name(b.rule) << "\"";
  if (b.rule == pm::BreakRule::CriticalStretch)
    out << "\ncritical_stretch = " << b.critical_stretch;
  out << "\n";
  if (b.next) {
    out << "[bond.next]\n";
    law(*b.next, shells[1]);
  }
  out.precision(old);
}

} // namespace bridge
