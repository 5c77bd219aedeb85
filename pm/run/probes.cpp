#include "probes.hpp"

#include <limits>
#include <stdexcept>

namespace pm {

std::vector<ResolvedProbe> resolve_probes(const std::vector<ProbeSpec>& specs, const Model& model,
                                          const Particles& p) {
  std::vector<ResolvedProbe> out;
  for (const ProbeSpec& s : specs) {
    ResolvedProbe r;
    r.name = s.name;
    if (s.kind == ProbeSpec::Kind::Point) {
      double best = std::numeric_limits<double>::max();
      std::uint32_t arg = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3 d = p.position(i) - s.at;
        if (dot(d, d) < best) {
          best = dot(d, d);
          arg = std::uint32_t(i);
        }
      }
      r.particles = {arg};
    } else {
      bool found = false;
      for (const Group& g : model.groups)
        if (g.name == s.group) {
          r.particles = g.particles;
          found = true;
        }
      if (!found)
        throw std::invalid_argument("probe '" + s.name + "': unknown group '" + s.group + "'");
    }
    out.push_back(std::move(r));
  }
  return out;
}

Vec3 probe_force(const ResolvedProbe& probe, const Particles& p) {
  Vec3 f{0, 0, 0};
  for (std::uint32_t i : probe.particles)
    f = f + p.force(i);
  return f;
}

} // namespace pm
