// A single-bond-type lattice material as the bridge sees it: the lattice, spacing, plate
// thickness, density and one pm::BondTypeSpec, resolved into per-shell laws with pm's own
// functions (pm::resolve_shell_law, pm::resolve_break_length), so that every prediction
// uses exactly the laws and break lengths a pm run would build.
#pragma once

#include <vector>

#include "lattice_bonds.hpp"
#include "pm/force_law.hpp"
#include "pm/model_builder.hpp"

namespace bridge {

struct LatticeMaterial {
  pm::LatticeKind lattice = pm::LatticeKind::Hex2D;
  double r0 = 0;         // nearest spacing [m]
  double thickness = 0;  // plate thickness [m], 2-D only (0 in 3-D)
  double density = 0;    // [kg/m^3]
  pm::BondTypeSpec bond; // laws per shell and break rule, exactly as pm reads them
};

// One neighbour shell after resolution.
struct ShellLaw {
  pm::PowerLaw law;
  double rest_length = 0;     // [m]; F(rest_length) = 0
  double break_length = 0;    // [m]; pm breaks the bond once r > break_length
  double critical_length = 0; // min(break_length, r_m) [m]: where the bond breaks or softens
};

// Throws std::invalid_argument on an incomplete or inconsistent description.
void validate(const LatticeMaterial& m);
std::vector<ShellLaw> resolve_shells(const LatticeMaterial& m);

// Volume per site [m^3] (2-D: area per site times thickness), and particle mass [kg].
double site_volume(const LatticeMaterial& m);
double particle_mass(const LatticeMaterial& m);

// Convenience constructors: stiffness k [N/m] per shell, break rule.
pm::BondTypeSpec make_bond_type(const std::string& name, const std::string& phase_a,
                                const std::string& phase_b, int p, int q, double k,
                                pm::BreakRule rule, double critical_stretch = 0);
LatticeMaterial make_hex_material(int p, int q, double k, double r0, double thickness,
                                  double density, pm::BreakRule rule = pm::BreakRule::PeakForce,
                                  double critical_stretch = 0);
LatticeMaterial make_bcc_material(int p, int q, double k, int p2, int q2, double k2, double r0,
                                  double density, pm::BreakRule rule = pm::BreakRule::PeakForce,
                                  double critical_stretch = 0);
LatticeMaterial make_bcc_nearest_material(int p, int q, double k, double r0, double density);

// A pm model description of a specimen of this material cut to `shape` (one phase named
// bond.phase_a, the material's bond type), ready for pm::build_model.
pm::ModelSpec single_phase_model_spec(const LatticeMaterial& m, pm::RegionPtr shape);

} // namespace bridge
