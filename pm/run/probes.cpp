#include "probes.hpp"

#include "pm/errors.hpp"
#include <cmath>
#include <limits>
#include <sstream>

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
      if (!(std::sqrt(best) <= 2 * model.r0)) {
        std::ostringstream m;
        m.precision(6);
        m << "probe '" << s.name << "': the point (" << s.at[0] << ", " << s.at[1] << ", "
          << s.at[2] << ") is " << std::sqrt(best) / model.r0
          << " r0 from the nearest particle; a point probe must lie on the specimen";
        throw ModelError(m.str(), "probe." + s.name);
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
        throw ModelError("probe '" + s.name + "': unknown group '" + s.group + "'",
                         "probe." + s.name);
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
