// Force probes: the net interparticle force on the particle nearest a point, or the resultant
// over a group (minus the support reaction when the group is held by a boundary condition).
#pragma once

#include <string>
#include <vector>

#include "pm/case/case_file.hpp"
#include "pm/simulation.hpp"

namespace pm {

struct ResolvedProbe {
  std::string name;
  std::vector<std::uint32_t> particles; // one particle (point probe) or a group
};

std::vector<ResolvedProbe> resolve_probes(const std::vector<ProbeSpec>& specs, const Model& model,
                                          const Particles& p);
// Sum of f over the probe's particles [N].
Vec3 probe_force(const ResolvedProbe& probe, const Particles& p);

} // namespace pm
