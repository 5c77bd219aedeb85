#include "sweep.hpp"

#include <cmath>
#include <iomanip>
#include <string>

#include "bond_properties.hpp"
#include "finite_specimen.hpp"
#include "forward_report.hpp"

namespace bridge {

void write_sweep_csv(const SweepOptions& o, std::ostream& out) {
  out << "sweep,p,q,r0_m,t_m,nx,ny,particles,k_N_per_m,G,E_Pa,nu,c_L_m_per_s,c_T_m_per_s,"
         "sigma_t_x_Pa,sigma_t_y_Pa,peak_strain,E_eff_Pa,E_eff_over_E\n";
  out << std::setprecision(10);
  auto line = [&](const std::string& name, const LatticeMaterial& m,
                  const FiniteSpecimenModulus* f) {
    const ForwardReport r = forward_report(m);
    out << name << "," << m.bond.nearest.p << "," << m.bond.nearest.q << "," << m.r0 << ","
        << m.thickness << ",";
    if (f)
      out << f->nx << "," << f->ny << "," << f->particles << ",";
    else
      out << ",,,";
    out << r.shells[0].k << "," << r.shells[0].G << "," << r.plate->E << "," << r.plate->nu << ","
        << r.waves[0].longitudinal << "," << r.waves[0].transverse_fast << ","
        << r.strength->directions[0].stress << "," << r.strength->directions[1].stress << ","
        << r.shells[0].peak_strain << ",";
    if (f)
      out << f->E_eff << "," << f->E_eff / f->E_cauchy_born;
    else
      out << ",";
    out << "\n";
  };
  for (const auto& [p, q] : o.pq)
    line("pq_fixed_k", make_hex_material(p, q, o.k, o.r0, o.r0, o.density), nullptr);
  // Well depth of the base (7, 14) bond: U0 = k r0^2 / ((p-1)(q-1)).
  const double U0 = o.k * o.r0 * o.r0 / (6.0 * 13.0);
  for (const auto& [p, q] : o.pq) {
    const double k = U0 * (p - 1) * (q - 1) / (o.r0 * o.r0);
    line("pq_fixed_U0", make_hex_material(p, q, k, o.r0, o.r0, o.density), nullptr);
  }
  const double G = o.k * std::pow(o.r0, 8) / 7.0; // (7, 14): k = 7 G / r0^8
  for (double r0 : o.r0_values) {
    LatticeMaterial m = make_hex_material(7, 14, 1.0, r0, r0, o.density);
    m.bond.nearest.k.reset();
    m.bond.nearest.G = G;
    line("r0_fixed_G", m, nullptr);
  }
  for (double r0 : o.r0_values)
    line("r0_fixed_k", make_hex_material(7, 14, o.k, r0, r0, o.density), nullptr);
  const LatticeMaterial base = make_hex_material(7, 14, o.k, o.r0, o.r0, o.density);
  for (int axis : {1, 0})
    for (int n : o.sizes) {
      const int ny = std::max(2, int(std::lround(n / (std::sqrt(3.0) / 2.0))));
      const FiniteSpecimenModulus f = finite_specimen_modulus(base, n, ny, axis);
      line(axis == 0 ? "size_x" : "size_y", base, &f);
    }
}

} // namespace bridge
