#include "heterogeneity.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "errors.hpp"

namespace pm {
namespace {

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
  s.break2.assign(s.neighbour.size(), 1e300);
  std::vector<double> weakest(model.classes.size(), 1e300);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < s.stride; ++k) {
      const std::size_t slot = s.slot(i, k);
      const int c = s.bond_class[slot];
      const std::uint32_t j = s.neighbour[slot];
      if (c == 0 || j < i)
        continue;
      const BondClass& b = model.classes.classes[c];
      if (b.break_length >= 1e150)
        continue; // never breaks
      const double eps = b.break_length / b.rest_length - 1.0;
      const double r = b.rest_length * (1.0 + eps * factor());
      s.break2[slot] = r * r;
      const std::size_t partner = s.partner_slot(i, j);
      if (partner != std::size_t(-1))
        s.break2[partner] = r * r;
      weakest[c] = std::min(weakest[c], r);
    }
  for (std::size_t c = 1; c < model.classes.size(); ++c)
    if (weakest[c] < 1e150)
      model.classes.classes[c].break_length = weakest[c];
}

} // namespace pm
