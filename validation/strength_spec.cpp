#include "strength_spec.hpp"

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
  if (auto seed = r.optional_integer("seed", 0, std::numeric_limits<std::int64_t>::max()))
    s.seed = std::uint64_t(*seed);
  r.finish();
  return s;
}

} // namespace validation
