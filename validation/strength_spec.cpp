#include "strength_spec.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include "pm/case/toml_reader.hpp"

namespace validation {

StrengthSpec strength_spec_from_toml(toml::table& table, const std::string& file,
                                     const std::string& where) {
  pm::TomlReader r(table, file, where);
  StrengthSpec s;
  s.test = r.string_or("test", "brazilian", {"brazilian", "tension"}) == "tension"
               ? StrengthTest::Tension
               : StrengthTest::Brazilian;
  s.orientation = r.string_or("orientation", "across", {"across", "along"}) == "along"
                      ? LoadOrientation::Along
                      : LoadOrientation::Across;
  if (r.has("target")) {
    if (r.raw().get("target")->is_string())
      r.string("target", {"sigma_t"}); // the material's own tensile strength
    else
      s.target = r.number("target", pm::positive());
  }
  s.size_r0 = r.number_or("size_r0", s.size_r0, pm::in_range(8, 2000));
  s.bar_length = r.number_or("bar_length", s.bar_length, pm::in_range(1, 50));
  s.flat_angle = r.number_or("flat_angle", s.flat_angle, pm::in_range(0, 30));
  s.contact_stiffness =
      r.number_or("contact_stiffness", s.contact_stiffness, pm::in_range(0.05, 10));
  s.tolerance = r.number_or("tolerance", s.tolerance, pm::in_range(1e-4, 0.5));
  s.max_iterations = int(r.optional_integer("max_iterations", 1, 100).value_or(s.max_iterations));
  s.loading.transit_times = r.number_or("loading", s.loading.transit_times, pm::in_range(5, 1e4));
  s.loading.quasi_static_tolerance = r.number_or(
      "quasi_static_tolerance", s.loading.quasi_static_tolerance, pm::in_range(1e-4, 1));
  s.G_c = r.optional_number("G_c", pm::positive());
  s.K_IC = r.optional_number("K_IC", pm::positive());
  if (s.G_c && s.K_IC)
    r.fail("K_IC", "give G_c or K_IC, not both");
  s.weibull_modulus = r.optional_number("weibull_modulus", pm::in_range(0.1, 1000));
  s.normal_spread = r.optional_number("normal_spread", pm::in_range(0, 1));
  if (s.weibull_modulus && s.normal_spread)
    r.fail("normal_spread", "weibull_modulus or normal_spread, not both");
  s.site_jitter = r.number_or("site_jitter", 0.0, pm::in_range(0, 0.25));
  s.rotation = r.number_or("rotation", 0.0, pm::in_range(-360, 360));
  const bool activation_given = r.has("contact_activation"); // number_or writes the default
  s.contact_activation = r.number_or("contact_activation", 1.0, pm::in_range(0.3, 1));
  if (s.test == StrengthTest::Brazilian && s.contact_activation > 1 - 2 * s.site_jitter + 1e-12)
    r.fail(activation_given ? "contact_activation" : "site_jitter",
           "contact_activation <= 1 - 2 site_jitter (the shortest bond, in r0: contacts act "
           "across broken bonds)");
  if (s.rotation != 0 && s.test != StrengthTest::Brazilian)
    r.fail("rotation", "a rotation with test = \"brazilian\" only");
  if (auto seed = r.optional_integer("seed", 0, std::numeric_limits<std::int64_t>::max()))
    s.seed = std::uint64_t(*seed);
  s.mode = r.string_or("mode", "calibrate", {"calibrate", "orientation"}) == "orientation"
               ? StrengthSpec::Mode::Orientation
               : StrengthSpec::Mode::Calibrate;
  s.critical_stretch = r.optional_number("critical_stretch", pm::in_range(1e-7, 0.5));
  if (r.has("seeds")) {
    for (double v : r.numbers("seeds", 0)) {
      if (!(v >= 0 && v < 9.007199254740992e15 && v == std::floor(v)))
        r.fail("seeds", "an array of integer seeds >= 0");
      s.seeds.push_back(std::uint64_t(v));
    }
  }
  if (s.mode == StrengthSpec::Mode::Calibrate && (s.critical_stretch || !s.seeds.empty()))
    r.fail(s.critical_stretch ? "critical_stretch" : "seeds",
           "mode = \"orientation\" (the "
           "calibration finds the stretch itself, for `seed`)");
  r.finish();
  return s;
}

} // namespace validation
