#include "case_targets.hpp"

#include <cmath>
#include <iomanip>
#include <map>
#include <new>
#include <sstream>

#include "calibration.hpp"
#include "forward_report.hpp"
#include "pm/case/toml_reader.hpp"

namespace bridge {
namespace {

double density_of(const pm::CaseFile& cf, const pm::BondTypeSpec& b) {
  std::map<std::string, double> rho;
  for (const pm::PhaseSpec& p : cf.model.phases)
    rho[p.name] = p.density;
  return 0.5 * (rho.at(b.phase_a) + rho.at(b.phase_b));
}

LatticeMaterial material_of(const pm::CaseFile& cf, const pm::BondTypeSpec& b) {
  LatticeMaterial m;
  m.lattice = cf.model.specimen.lattice;
  m.r0 = cf.model.specimen.r0;
  m.thickness = cf.model.specimen.thickness;
  m.density = density_of(cf, b);
  m.bond = b;
  return m;
}

} // namespace

void resolve_bond_targets(pm::CaseFile& cf) {
  std::ostringstream record;
  record << std::setprecision(12);
  for (pm::BondTypeSpec& b : cf.model.bond_types) {
    if (!b.target)
      continue;
    CalibrationTarget t;
    t.lattice = cf.model.specimen.lattice;
    t.E = b.target->E;
    t.sigma_t = b.target->sigma_t;
    t.density = density_of(cf, b);
    t.r0 = cf.model.specimen.r0;
    t.thickness = cf.model.specimen.thickness;
    t.p = b.nearest.p;
    t.q = b.nearest.q;
    t.nu = b.target->nu;
    t.next_ratio = b.target->next_ratio;
    t.name = b.name;
    t.phase = b.phase_a;
    Calibration c;
    const std::string where = cf.location_of("bond." + b.name) + ": [[bond]] '" + b.name + "': ";
    try {
      c = calibrate(t);
    } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {
      throw pm::CaseError(where + "the target cannot be met: " + e.what());
    }
    const pm::ShellLawSpec& law = c.material.bond.nearest;
    if (!(std::isfinite(c.k) && c.k > 0) || !(law.k ? std::isfinite(*law.k) : true) ||
        !std::isfinite(c.k_next) || !std::isfinite(c.ideal_strength))
      throw pm::CaseError(where + "the calibration gives no finite bond stiffness for E = " +
                          std::to_string(b.target->E) +
                          " Pa, sigma_t = " + std::to_string(b.target->sigma_t) +
                          " Pa at this r0 and thickness; check the units (SI: Pa, m)");
    const pm::BondTargetSpec target = *b.target;
    const std::string name = b.name, pa = b.phase_a, pb = b.phase_b;
    b = c.material.bond;
    b.name = name;
    b.phase_a = pa;
    b.phase_b = pb;
    b.target.reset();
    record << "\n[resolved.bonds.\"" << name << "\"]  # from the bridge's calibration\n"
           << "E = " << target.E << "\nsigma_t = " << target.sigma_t << "\nk = " << c.k << "\n";
    if (c.k_next > 0)
      record << "k_next = " << c.k_next << "\n";
    record << "break = \""
           << (b.rule == pm::BreakRule::PeakForce ? "peak"
               : b.rule == pm::BreakRule::Never   ? "never"
                                                  : "stretch")
           << "\"\n";
    if (b.rule == pm::BreakRule::CriticalStretch)
      record << "critical_stretch = " << b.critical_stretch << "\n";
    record << "ideal_strength = " << c.ideal_strength << "\n";
  }
  cf.resolved_toml += record.str();
}

int forward_case(const std::string& path, std::ostream& out, std::ostream&) {
  pm::CaseFile cf = pm::read_case_file(path); // CaseError: exit code 2, as for `run`
  resolve_bond_targets(cf);
  for (const pm::BondTypeSpec& b : cf.model.bond_types) {
    out << "== bond type '" << b.name << "' (" << b.phase_a << " - " << b.phase_b << "), density "
        << density_of(cf, b) << " kg/m^3\n";
    try {
      print_forward_report(
          forward_report(material_of(cf, b), cf.time_step.max_compression, cf.time_step.safety),
          out);
    } catch (const std::invalid_argument& e) {
      out << "  cannot report: " << e.what() << "\n";
    }
    out << "\n";
  }
  return 0;
}

} // namespace bridge
