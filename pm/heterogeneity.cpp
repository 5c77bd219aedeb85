#include "heterogeneity.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "errors.hpp"

namespace pm {
namespace {

// Calls fn(i, j, slot, partner, class) once per bond, from its i < j side, in slot order; the
// partner slot (j's, or -1) gets the same per-bond values so the pair stays symmetric.
template <class Fn> void for_each_bond(const BondSlots& s, std::size_t n, Fn&& fn) {
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < s.stride; ++k) {
      const std::size_t slot = s.slot(i, k);
      const int c = s.bond_class[slot];
      const std::uint32_t j = s.neighbour[slot];
      if (c == 0 || j < i)
        continue;
      fn(std::uint32_t(i), j, slot, s.partner_slot(i, j), c);
    }
}

// Uniform in (0, 1) from 53 bits of the generator's output.
double uniform(std::mt19937_64& g) {
  return (double(g() >> 11) + 0.5) * 0x1.0p-53;
}

} // namespace

void apply_strength_disorder(const StrengthDisorder& d, Model& model, State& state) {
  if (d.kind == StrengthDisorder::Kind::None)
    return;
  if (d.kind == StrengthDisorder::Kind::Weibull && !(d.weibull_modulus > 0))
    throw ModelError("strength disorder: the Weibull modulus must be positive", "heterogeneity");
  if (d.kind == StrengthDisorder::Kind::Normal && !(d.normal_spread >= 0))
    throw ModelError("strength disorder: the normal spread must be >= 0", "heterogeneity");
  std::mt19937_64 g(d.seed);
  const double lambda = d.kind == StrengthDisorder::Kind::Weibull
                            ? 1.0 / std::tgamma(1.0 + 1.0 / d.weibull_modulus)
                            : 1.0;
  auto factor = [&] {
    if (d.kind == StrengthDisorder::Kind::Weibull)
      return lambda * std::pow(-std::log(uniform(g)), 1.0 / d.weibull_modulus);
    const double z =
        std::sqrt(-2.0 * std::log(uniform(g))) * std::cos(2.0 * std::numbers::pi * uniform(g));
    return std::max(0.05, 1.0 + d.normal_spread * z);
  };
  BondSlots& s = state.slots;
  const std::size_t n = state.particles.size();
  if (s.break2.empty())
    s.break2.assign(s.neighbour.size(), 1e300);
  std::vector<double> weakest(model.classes.size(), 1e300);
  for_each_bond(s, n,
                [&](std::uint32_t, std::uint32_t, std::size_t slot, std::size_t partner, int c) {
                  const BondClass& b = model.classes.classes[c];
                  if (b.break_length >= 1e150)
                    return; // never breaks
                  // The class's stretch eps = r_break / r_rest - 1 of the bond's own rest length
                  // (s r_rest with site jitter, whose classes keep their lengths). Breaking is
                  // by length, so a stiffness weight w (stiffness_scale) does not enter.
                  const double eps = b.break_length / b.rest_length - 1.0;
                  const double rest = s.scale(slot) * b.rest_length;
                  const double r = rest * (1.0 + eps * factor());
                  s.break2[slot] = r * r;
                  if (partner != std::size_t(-1))
                    s.break2[partner] = r * r;
                  // The kernel's pre-filter length: with site jitter in the class's own units, r /
                  // s (the kernel compares r / s with it; bond_forces.cpp).
                  weakest[c] = std::min(weakest[c], r / s.scale(slot));
                });
  for (std::size_t c = 1; c < model.classes.size(); ++c)
    if (weakest[c] < 1e150)
      model.classes.classes[c].break_length = weakest[c];
}

void apply_site_jitter(const SiteJitter& jit, Model& model, State& state) {
  if (jit.fraction == 0.0)
    return;
  if (!(jit.fraction > 0.0 && jit.fraction <= 0.25))
    throw ModelError("site jitter must be in [0, 0.25] (of r0)", "heterogeneity");
  Particles& p = state.particles;
  const std::size_t n = p.size();
  const int dim = p.dim;
  const double radius = jit.fraction * model.r0;
  // Which phases move (all without a list).
  std::vector<char> moves(model.phase_names.size(), jit.phases.empty() ? 1 : 0);
  for (const std::string& name : jit.phases) {
    const auto it = std::find(model.phase_names.begin(), model.phase_names.end(), name);
    if (it == model.phase_names.end())
      throw ModelError("site jitter: unknown phase '" + name + "'", "heterogeneity");
    moves[std::size_t(it - model.phase_names.begin())] = 1;
  }
  std::mt19937_64 g(jit.seed ^ kJitterStream);
  for (std::size_t i = 0; i < n; ++i) {
    double u[3] = {0, 0, 0}, r2 = 2.0;
    while (r2 > 1.0) {
      r2 = 0.0;
      for (int d = 0; d < dim; ++d) {
        u[d] = 2.0 * uniform(g) - 1.0;
        r2 += u[d] * u[d];
      }
    }
    if (!moves[p.phase[i]])
      continue;
    for (int d = 0; d < dim; ++d)
      p.x[d][i] += radius * u[d];
  }
  // Rest length of every bond = its length now; both slots of a bond get the same bits
  // (computed from i < j and copied), so the pair forces cancel exactly.
  BondSlots& s = state.slots;
  s.rest_scale.assign(s.neighbour.size(), 1.0);
  s.break2.assign(s.neighbour.size(), 1e300);
  for_each_bond(
      s, n, [&](std::uint32_t i, std::uint32_t j, std::size_t slot, std::size_t partner, int c) {
        double r2 = 0.0;
        for (int d = 0; d < dim; ++d) {
          const double dx = p.x[d][i] - p.x[d][j];
          r2 += dx * dx;
        }
        const BondClass& b = model.classes.classes[c];
        const double scale = std::sqrt(r2) / b.rest_length;
        const double br = b.break_length >= 1e150 ? 1e300 : scale * b.break_length;
        for (std::size_t at : {slot, partner})
          if (at != std::size_t(-1)) {
            s.rest_scale[at] = scale;
            s.break2[at] = br >= 1e150 ? 1e300 : br * br;
          }
      });
  // The classes keep their break lengths: the kernel's pre-filter compares r / s with them,
  // which is exact for every bond here (bond_forces.cpp).
}

} // namespace pm
