// Particle state as structure of arrays: positions, velocities, forces and per-particle tags.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "vec.hpp"

namespace pm {

struct Particles {
  int dim = 2;                          // 2 or 3; components >= dim are unused (empty)
  std::array<std::vector<double>, 3> x; // position [m]
  std::array<std::vector<double>, 3> v; // velocity [m/s]
  std::array<std::vector<double>, 3> f; // net interparticle force [N]
  std::vector<std::uint8_t> phase;      // index into the material's phase table
  std::vector<std::uint8_t> motion;     // index into the motion-class table (mass, constraints)

  std::size_t size() const { return phase.size(); }

  void resize(int dimension, std::size_t n) {
    dim = dimension;
    for (int c = 0; c < 3; ++c) {
      const std::size_t m = c < dim ? n : 0;
      x[c].assign(m, 0.0);
      v[c].assign(m, 0.0);
      f[c].assign(m, 0.0);
    }
    phase.assign(n, 0);
    motion.assign(n, 0);
  }
  Vec3 position(std::size_t i) const { return {x[0][i], x[1][i], dim == 3 ? x[2][i] : 0.0}; }
  Vec3 velocity(std::size_t i) const { return {v[0][i], v[1][i], dim == 3 ? v[2][i] : 0.0}; }
  Vec3 force(std::size_t i) const { return {f[0][i], f[1][i], dim == 3 ? f[2][i] : 0.0}; }
};

// Mass and per-component constraint of a set of particles. A constrained component has
// inverse mass 0, so forces do not change its velocity; its velocity is prescribed.
struct MotionClass {
  double mass = 0.0;                // [kg]
  std::array<double, 3> inv_mass{}; // [1/kg], 0 on constrained components
  std::uint8_t phase = 0;
  std::uint8_t constrained_mask = 0; // bit c set: component c is prescribed
};

// 1/m of every motion class per component, as flat arrays [1/kg]: hot loops vectorise with a
// gather from a double array but not from the MotionClass structs (mc[m[i]].inv_mass[d]).
// count = 0 (or mc = nullptr) gives empty tables.
// With per-particle masses (Model::mass_scale) `particle` holds 1 / mass_scale[i], so
// 1/m_i = table[d][motion[i]] * particle[i]; empty: every particle has its class's mass (the
// regular lattices' path, no extra load).
struct InverseMassTable {
  std::array<std::vector<double>, 3> table; // [component][motion class]
  std::vector<double> particle;             // [particle], 1 / mass_scale; empty: all 1
  InverseMassTable() = default;             // empty (the kernels' "no kick")
  InverseMassTable(const MotionClass* mc, std::size_t count, int dim,
                   const std::vector<double>& mass_scale = {}) {
    for (int d = 0; d < dim && mc; ++d)
      for (std::size_t c = 0; c < count; ++c)
        table[d].push_back(mc[c].inv_mass[d]);
    particle.reserve(mass_scale.size());
    for (double s : mass_scale)
      particle.push_back(1.0 / s);
  }
};

} // namespace pm
