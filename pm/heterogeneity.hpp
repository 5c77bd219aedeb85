// Seeded heterogeneity of a lattice: per-bond strength disorder, and site perturbation
// (apply_site_jitter, below). A regular lattice with one
// strength for every bond fails along its own rows (a Brazilian disc loaded along the rows is
// 1.8x stronger than across them); scattering the break stretch removes that bias.
//
// Each bond's critical stretch is its class's, eps_c = r_break / r_rest - 1 (the force peak
// or the case's critical stretch), times a factor xi drawn once per bond:
//   weibull: xi = lambda (-ln(1 - u))^(1/m), lambda = 1 / Gamma(1 + 1/m) (mean 1), modulus m
//   normal:  xi = 1 + s z, z standard normal (Box-Muller), truncated to xi >= 0.05
// u from std::mt19937_64 (whose output the C++ standard fixes) as (x >> 11) 2^-53, bonds
// drawn in ascending (i, slot) order with i < j: the same seed gives the same bonds on every
// machine and thread count. The seed is part of the case, so the run file records it.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "model.hpp"

namespace pm {

struct StrengthDisorder {
  enum class Kind { None, Weibull, Normal };
  Kind kind = Kind::None;
  double weibull_modulus = 0; // m > 0
  double normal_spread = 0;   // s >= 0, relative standard deviation
  std::uint64_t seed = 0;
};

// Seeded site perturbation: every particle moved by a displacement drawn uniformly in the
// disc (2-D) or ball (3-D) of radius fraction r0, after the groups, phases and bonds are made
// (so those are the regular lattice's). Each bond's rest length is then its initial length
// (BondSlots::rest_scale), so the specimen is stress-free at t = 0, and its break length
// scales with it (s r_break). Draws: std::mt19937_64 seeded with seed ^ kJitterStream (a
// stream apart from the strength draws), particles in index order, two (three) uniforms in
// [-1, 1) per try, rejected outside the unit disc (ball): the same seed gives the same sites
// on every machine. With `phases` only the particles of those phases move (a rigid platen
// keeps its flat face); the draws are still made for every particle, so a moved particle's
// displacement does not depend on which phases are selected.
struct SiteJitter {
  // (A constructor, so `{fraction, seed}` still initialises it without the phase list.)
  SiteJitter(double f = 0, std::uint64_t s = 0, std::vector<std::string> ph = {})
      : fraction(f), seed(s), phases(std::move(ph)) {}
  double fraction = 0; // of r0, in [0, 0.25]; 0 = off
  std::uint64_t seed = 0;
  std::vector<std::string> phases; // empty: every phase
};
inline constexpr std::uint64_t kJitterStream = 0x9E3779B97F4A7C15ull;

// Moves the particles and fills slots.rest_scale and (for breakable bonds) slots.break2 =
// (s r_break)^2; the classes keep their lengths (the kernel's pre-filter compares r / s with
// them). Call before
// apply_strength_disorder (which then scatters each bond's own stretch).
void apply_site_jitter(const SiteJitter& j, Model& model, State& state);

// Fills state.slots.break2 per bond and lowers each class's break length to its weakest
// bond's (the kernel's pre-filter; with site jitter the weakest r_break / s). Bonds that never
// break stay unbreakable. Call after the model is built and before the Simulation is made
// (BondClassTable::finalize runs there).
void apply_strength_disorder(const StrengthDisorder& d, Model& model, State& state);

} // namespace pm
