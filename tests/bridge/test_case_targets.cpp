// Case files may give a bond type by target properties; the bridge resolves them and the
// engine then builds exactly the calibrated lattice.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bridge/case_targets.hpp"
#include "bridge/forward_report.hpp"
#include "pm/case/case_file.hpp"
#include "pm/case/toml_reader.hpp"

namespace {

std::string write_case(const std::string& bond_lines, const std::string& name) {
  std::ifstream in(std::string(PMFRAG_TEST_DATA_DIR) + "/cases/small_pull.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string from = "p = 7\nq = 14\nk = 8.66e7\nbreak = \"peak\"\n";
  text.replace(text.find(from), from.size(), bond_lines);
  const auto dir = std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "bridge_case_tests";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / (name + ".toml")).string();
  std::ofstream(path) << text;
  return path;
}

TEST(CaseTargets, TargetBondIsCalibratedAndForwardReturnsTheTargets) {
  const double E = 30e9, sigma_t = 15e6;
  const std::string path = write_case("p = 7\nq = 14\nE = 30e9\nsigma_t = 15e6\n", "targets");
  pm::CaseFile cf = pm::read_case_file(path);
  ASSERT_TRUE(cf.model.bond_types[0].target.has_value());
  EXPECT_THROW(pm::build_model(cf.model), pm::ModelError); // unresolved
  bridge::resolve_bond_targets(cf);
  const pm::BondTypeSpec& b = cf.model.bond_types[0];
  EXPECT_FALSE(b.target.has_value());
  ASSERT_TRUE(b.nearest.k.has_value());
  EXPECT_NEAR(*b.nearest.k, std::sqrt(3.0) * E * 0.002 / 2,
              1e-9 * *b.nearest.k); // k = sqrt(3) E t / 2
  EXPECT_EQ(b.rule, pm::BreakRule::CriticalStretch);
  // Forward map of what the engine will build returns the targets.
  bridge::LatticeMaterial m{pm::LatticeKind::Hex2D, 0.002, 0.002, 2700, b};
  EXPECT_NEAR(bridge::young_modulus(m), E, 1e-9 * E);
  const auto report = bridge::forward_report(m);
  ASSERT_TRUE(report.strength.has_value());
  EXPECT_NEAR(report.strength->tensile_strength, sigma_t, 1e-6 * sigma_t);
  // The resolved case records targets and derived values, and still reads.
  EXPECT_NE(cf.resolved_toml.find("[resolved.bonds.\"rock-rock\"]"), std::string::npos)
      << cf.resolved_toml;
  const pm::BuiltModel built = pm::build_model(cf.model);
  EXPECT_NEAR(built.model.classes.classes[1].break_length, 0.002 * (1 + b.critical_stretch), 1e-15);
}

TEST(CaseTargets, UnreachableStrengthAndForbiddenKeysAreCaseErrors) {
  // sigma_t above the (7,14) lattice's ideal strength (about 0.036 E).
  pm::CaseFile cf =
      pm::read_case_file(write_case("p = 7\nq = 14\nE = 30e9\nsigma_t = 5e9\n", "too_strong"));
  EXPECT_THROW(bridge::resolve_bond_targets(cf), pm::CaseError);
  EXPECT_THROW(
      pm::read_case_file(write_case("p = 7\nq = 14\nE = 30e9\nsigma_t = 1e7\nk = 1e8\n", "k_too")),
      pm::CaseError);
  EXPECT_THROW(pm::read_case_file(
                   write_case("p = 7\nq = 14\nE = 30e9\nsigma_t = 1e7\nnu = 0.25\n", "nu_2d")),
               pm::CaseError);
}

} // namespace
