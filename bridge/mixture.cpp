#include "mixture.hpp"

#include <cmath>
#include <stdexcept>

#include "cauchy_born.hpp"

namespace bridge {
namespace {

const pm::PhaseSpec& phase(const MultiPhaseMaterial& mp, const std::string& name) {
  for (const pm::PhaseSpec& p : mp.phases)
    if (p.name == name)
      return p;
  throw std::invalid_argument("unknown phase '" + name + "'");
}

} // namespace

LatticeMaterial bond_type_material(const MultiPhaseMaterial& mp, const pm::BondTypeSpec& b) {
  LatticeMaterial m;
  m.lattice = mp.lattice;
  m.r0 = mp.r0;
  m.thickness = mp.thickness;
  m.density = 0.5 * (phase(mp, b.phase_a).density + phase(mp, b.phase_b).density);
  m.bond = b;
  return m;
}

std::vector<BondTypeConstants> bond_type_constants(const MultiPhaseMaterial& mp) {
  std::vector<BondTypeConstants> out;
  for (const pm::BondTypeSpec& b : mp.bond_types) {
    BondTypeConstants c;
    c.name = b.name;
    c.phase_a = b.phase_a;
    c.phase_b = b.phase_b;
    c.interface = b.phase_a != b.phase_b;
    c.report = forward_report(bond_type_material(mp, b));
    out.push_back(std::move(c));
  }
  return out;
}

MixtureBounds voigt_reuss(const std::vector<Eigen::MatrixXd>& C, const std::vector<double>& f,
                          const std::vector<double>& density) {
  if (C.empty() || C.size() != f.size() || C.size() != density.size())
    throw std::invalid_argument("mixture: one stiffness, fraction and density per phase");
  double sum = 0;
  for (double x : f) {
    if (!(x >= 0))
      throw std::invalid_argument("mixture: volume fractions must be non-negative");
    sum += x;
  }
  if (std::abs(sum - 1.0) > 1e-9)
    throw std::invalid_argument("mixture: volume fractions must sum to 1");
  const long n = C[0].rows();
  MixtureBounds b;
  b.voigt = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t a = 0; a < C.size(); ++a) {
    if (f[a] == 0)
      continue;
    b.voigt += f[a] * C[a];
    Eigen::FullPivLU<Eigen::MatrixXd> lu(C[a]);
    if (!lu.isInvertible())
      throw std::invalid_argument("mixture: a phase has a singular stiffness (unstable lattice)");
    S += f[a] * lu.inverse();
    b.density += f[a] * density[a];
  }
  b.reuss = S.inverse();
  auto young_nu = [](const Eigen::MatrixXd& Cm, double& E, double& nu) {
    const Eigen::MatrixXd Sm = Cm.inverse();
    E = 1.0 / Sm(0, 0);
    nu = -Sm(0, 1) / Sm(0, 0);
  };
  young_nu(b.voigt, b.E_voigt, b.nu_voigt);
  young_nu(b.reuss, b.E_reuss, b.nu_reuss);
  return b;
}

MixtureBounds phase_mixture_bounds(const MultiPhaseMaterial& mp, const std::vector<double>& f) {
  if (f.size() != mp.phases.size())
    throw std::invalid_argument("mixture: one volume fraction per phase");
  std::vector<Eigen::MatrixXd> C;
  std::vector<double> rho;
  for (const pm::PhaseSpec& p : mp.phases) {
    const pm::BondTypeSpec* own = nullptr;
    for (const pm::BondTypeSpec& b : mp.bond_types)
      if (b.phase_a == p.name && b.phase_b == p.name)
        own = &b;
    if (!own)
      throw std::invalid_argument("phase '" + p.name + "' has no bond type of its own");
    C.push_back(elastic_stiffness(bond_type_material(mp, *own)));
    rho.push_back(p.density);
  }
  return voigt_reuss(C, f, rho);
}

} // namespace bridge
