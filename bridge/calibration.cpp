#include "calibration.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <boost/math/tools/roots.hpp>

#include "bond_properties.hpp"
#include "forward_report.hpp"
#include "strength.hpp"

namespace bridge {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

LatticeMaterial with_rule(LatticeMaterial m, pm::BreakRule rule, double s) {
  m.bond.rule = rule;
  m.bond.critical_stretch = s;
  return m;
}

} // namespace

double critical_stretch_for_strength(const LatticeMaterial& m, double sigma_t) {
  if (!(sigma_t > 0))
    throw std::invalid_argument("target tensile strength must be positive");
  const double ideal = tensile_strength(with_rule(m, pm::BreakRule::PeakForce, 0)).tensile_strength;
  if (sigma_t > ideal * (1 + 1e-12))
    throw std::invalid_argument(
        "target tensile strength " + num(sigma_t) + " Pa exceeds the ideal strength " + num(ideal) +
        " Pa of this lattice with break at the force peak: no break rule can make the lattice "
        "stronger (choose a softer-tailed (p, q), e.g. (3, 5), or a lower target)");
  double s_hi = 0;
  for (const ShellLaw& s : resolve_shells(m))
    s_hi = std::max(s_hi, bond_properties(s).peak_strain);
  auto f = [&](double s) {
    return tensile_strength(with_rule(m, pm::BreakRule::CriticalStretch, s)).tensile_strength -
           sigma_t;
  };
  double lo = 1e-9 * s_hi;
  double flo = f(lo);
  if (flo > 0)
    throw std::invalid_argument("target tensile strength " + num(sigma_t) +
                                " Pa is too small to resolve (critical stretch below 1e-9)");
  const double fhi = f(s_hi);
  if (fhi <= 0)
    return s_hi;
  boost::math::tools::eps_tolerance<double> tol(52);
  std::uintmax_t iters = 200;
  const auto [a, b] = boost::math::tools::toms748_solve(f, lo, s_hi, flo, fhi, tol, iters);
  return std::abs(f(a)) <= std::abs(f(b)) ? a : b;
}

Calibration calibrate(const CalibrationTarget& t) {
  if (!(t.E > 0))
    throw std::invalid_argument("target Young's modulus E must be positive");
  if (!(t.sigma_t > 0))
    throw std::invalid_argument("target tensile strength must be positive");
  if (!(t.density > 0))
    throw std::invalid_argument("density must be positive");
  if (!(t.r0 > 0))
    throw std::invalid_argument("lattice spacing r0 must be positive");
  pm::PowerLaw::validate_exponents(t.p, t.q); // condition (4)
  Calibration c;
  LatticeMaterial& m = c.material;
  m.lattice = t.lattice;
  m.r0 = t.r0;
  m.density = t.density;
  if (t.lattice == pm::LatticeKind::Hex2D) {
    if (t.next_ratio || t.next_p || t.next_q)
      throw std::invalid_argument("hex2d has one neighbour shell: no next-shell parameters");
    if (t.nu && std::abs(*t.nu - 1.0 / 3.0) > 1e-9)
      throw std::invalid_argument(
          "the hex2d lattice of central nearest-neighbour bonds has nu = 1/3 "
          "(plane stress) fixed by its geometry; nu = " +
          num(*t.nu) +
          " cannot be met (a Poisson ratio other than 1/3 needs "
          "non-central or multi-shell interactions)");
    m.thickness = t.thickness > 0 ? t.thickness : t.r0;
    c.k = std::sqrt(3.0) * t.E * m.thickness / 2.0; // condition (2)
    m.bond = make_bond_type(t.name, t.phase, t.phase, t.p, t.q, c.k, pm::BreakRule::PeakForce);
  } else if (t.lattice == pm::LatticeKind::Bcc3D) {
    if (t.nu && t.next_ratio)
      throw std::invalid_argument("give either nu or next_ratio for bcc3d, not both");
    double ratio = 2.0 / 3.0; // isotropic (Zener A = 1), nu100 = 1/4
    if (t.nu) {
      if (!(*t.nu > 0 && *t.nu < 0.5))
        throw std::invalid_argument("bcc3d with central forces in a stress-free lattice has C12 = "
                                    "C44 (Cauchy relation), so "
                                    "nu along [100] = 1/(2 + 3 k2/k1) lies in (0, 1/2) for a "
                                    "stable lattice (k2 > 0); nu = " +
                                    num(*t.nu) + " cannot be met");
      ratio = (1.0 / *t.nu - 2.0) / 3.0;
    } else if (t.next_ratio) {
      if (!(*t.next_ratio > 0))
        throw std::invalid_argument(
            "next-shell stiffness ratio k2/k1 must be positive (k2 = 0 is the "
            "unstable nearest-only BCC)");
      ratio = *t.next_ratio;
    }
    c.k = std::sqrt(3.0) * t.r0 * t.E * (2 + 3 * ratio) / (9 * ratio * (1 + ratio)); // (2)
    c.k_next = ratio * c.k;
    m.bond = make_bond_type(t.name, t.phase, t.phase, t.p, t.q, c.k, pm::BreakRule::PeakForce);
    pm::ShellLawSpec next;
    next.p = t.next_p.value_or(t.p);
    next.q = t.next_q.value_or(t.q);
    pm::PowerLaw::validate_exponents(next.p, next.q);
    next.k = c.k_next;
    m.bond.next = next;
    c.notes.push_back("k2/k1 = " + num(ratio) + ", nu[100] = " + num(1 / (2 + 3 * ratio)) +
                      ", Zener anisotropy 2 C44/(C11 - C12) = " + num(2 / (3 * ratio)) +
                      (std::abs(ratio - 2.0 / 3.0) < 1e-12 ? " (isotropic)" : ""));
  } else if (pm::is_random_network(t.lattice)) {
    throw std::invalid_argument(
        "the bridge's target calibration (E, sigma_t -> k, break) is for the regular lattices: "
        "a random network's stiffness and strength depend on its disorder and are measured on "
        "the built network, not summed over one site; give k and the break rule of its [[bond]]s");
  } else {
    throw std::invalid_argument("cannot calibrate " + pm::to_string(t.lattice) +
                                ": the nearest-neighbour-only BCC lattice is unstable (C11 = C12)");
  }
  // Condition (3): strength.
  c.ideal_strength = tensile_strength(m).tensile_strength;
  if (t.sigma_t > c.ideal_strength * (1 + 1e-9))
    throw std::invalid_argument("target tensile strength " + num(t.sigma_t) +
                                " Pa (sigma_t/E = " + num(t.sigma_t / t.E) +
                                ") exceeds the ideal strength " + num(c.ideal_strength) +
                                " Pa (sigma_t/E = " + num(c.ideal_strength / t.E) +
                                ") of this lattice with break at the force peak");
  if (t.sigma_t >= c.ideal_strength * (1 - 1e-9)) {
    c.notes.push_back("target equals the ideal strength: break at the force peak");
  } else {
    const double s = critical_stretch_for_strength(m, t.sigma_t);
    m.bond.rule = pm::BreakRule::CriticalStretch;
    m.bond.critical_stretch = s;
    const double peak = bond_properties(resolve_shells(m)[0]).peak_strain;
    c.notes.push_back("sigma_t/E = " + num(t.sigma_t / t.E) + " is below the ideal-lattice value " +
                      num(c.ideal_strength / t.E) +
                      " (break at the force peak): critical stretch s = " + num(s) + ", " +
                      num(s / peak) + " of the peak strain " + num(peak) +
                      ". Rock-like strengths (sigma_t/E ~ 1e-4 .. 1e-3) always need such a "
                      "critical stretch well below the peak.");
  }
  return c;
}

} // namespace bridge
