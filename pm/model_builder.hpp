// From a specimen and material description to a ready Model and initial State: cuts the
// lattice, assigns phases, removes voids, resolves bond classes, masses and groups.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "boundary.hpp"
#include "contacts.hpp"
#include "heterogeneity.hpp"
#include "lattice.hpp"
#include "random_network.hpp"
#include "region.hpp"
#include "simulation.hpp"

namespace pm {

struct PhaseSpec {
  std::string name;
  double density = 0; // [kg/m^3]
};

enum class BreakRule { PeakForce, CriticalStretch, Never };

// The law of one neighbour shell: exponents and either the stiffness k at rest [N/m] or G.
struct ShellLawSpec {
  int p = 7, q = 14;
  std::optional<double> k; // [N/m]
  std::optional<double> G; // [N m^p]
};

// A bond type given by the continuum properties it should produce instead of k (or G) and a
// break rule; the bridge (bridge/case_targets.hpp) turns it into k, the next-shell k and the
// critical stretch before the model is built.
struct BondTargetSpec {
  double E = 0;                     // Young's modulus [Pa] (bcc3d: along [100])
  double sigma_t = 0;               // tensile strength [Pa]
  std::optional<double> nu;         // bcc3d: Poisson's ratio along [100]
  std::optional<double> next_ratio; // bcc3d: k_next / k instead of nu
};

struct BondTypeSpec {
  std::string name;
  std::string phase_a, phase_b; // unordered pair
  ShellLawSpec nearest;
  std::optional<ShellLawSpec> next; // BCC next-nearest shell (required for bcc3d)
  BreakRule rule = BreakRule::PeakForce;
  double critical_stretch = 0;          // (r_b - r_rest) / r_rest, for CriticalStretch
  std::optional<BondTargetSpec> target; // set: k, next and the break rule are still to resolve
};

struct PhaseRegionSpec {
  RegionPtr region;
  std::string phase;
};

struct SpecimenSpec {
  LatticeKind lattice = LatticeKind::Hex2D;
  double r0 = 0;           // [m]
  double thickness = 0;    // [m], 2-D only
  double rotation_deg = 0; // lattice turned about z (lattice.hpp) [degrees]
  // random2d / random3d: seed and rules of the network (dim and r0 are filled from the
  // lattice); unused on regular lattices.
  RandomNetworkSpec network;
  RegionPtr shape;                         // the specimen outline (may be a union of parts)
  std::string base_phase;                  // phase of every particle not in an inclusion
  std::vector<PhaseRegionSpec> inclusions; // later entries win
  std::vector<RegionPtr> voids;
};

struct GroupSpec {
  std::string name;
  RegionPtr region;
};

struct ConstraintSpec {
  std::string name;
  std::string group;
  std::uint8_t mask = 0;
  std::array<TimeFunction, 3> velocity{TimeFunction::constant(0), TimeFunction::constant(0),
                                       TimeFunction::constant(0)};
};

// [[boundary]] type = "force": a total force [N] per component on a group.
struct ForceLoadSpec {
  std::string name;
  std::string group;
  std::uint8_t mask = 0;
  std::array<TimeFunction, 3> force{TimeFunction::constant(0), TimeFunction::constant(0),
                                    TimeFunction::constant(0)};
};

struct InitialVelocitySpec {
  std::string group;
  std::uint8_t mask = 0;
  std::array<double, 3> value{};
};

struct ModelSpec {
  SpecimenSpec specimen;
  std::vector<PhaseSpec> phases;
  std::vector<BondTypeSpec> bond_types;
  // Phase pairs that touch without a bond (a platen against a specimen): no bond is made
  // between them, only the contact law acts (contacts must be on).
  std::vector<std::pair<std::string, std::string>> contact_only_pairs;
  std::vector<GroupSpec> groups;
  std::vector<ConstraintSpec> constraints;
  std::vector<ForceLoadSpec> force_loads;
  std::vector<InitialVelocitySpec> initial_velocities;
  ContactSettings contacts;           // SI units; stiffness 0: the stiffest bond's k at rest
  StrengthDisorder strength_disorder; // per-bond break stretch scatter (off by default)
  double local_damping = 0;           // [damping] local, alpha in [0, 1); 0 = off
  SiteJitter site_jitter;             // seeded site perturbation (off by default)
};

struct BuiltModel {
  Model model;
  State state;
};

struct BuildOptions {
  // Keep a group that selects no particle (for `pmfrag check`, which reports every such
  // group at once) instead of throwing.
  bool allow_empty_groups = false;
};

// Throws ModelError with a message naming the offending item (and its subject, see errors.hpp).
BuiltModel build_model(const ModelSpec& spec, const BuildOptions& options = {});

// The bond-class law of one shell: H from the shell's rest length.
PowerLaw resolve_shell_law(const ShellLawSpec& s, double rest_length);
double resolve_break_length(const BondTypeSpec& t, const PowerLaw& law, double rest_length);

} // namespace pm
