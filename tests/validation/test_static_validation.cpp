// `pmfrag validate static` (validation/static_validation.hpp): a plate with a hole, PM vs FEM
// vs the finite-width Kirsch factor; a two-phase specimen; a deliberate mismatch (wrong E in
// the FEM) that must fail the verdict, also through the command (exit 8); refusal of a case
// with no static load; the nominal strain and the reactions' balance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "open/open_case.hpp"
#include "pm/case/case_file.hpp"
#include "pm/errors.hpp"
#include "validation/static_validation.hpp"
#include "validation/validate_cli.hpp"

namespace {

using namespace validation;
constexpr double kR0 = 0.002;
const double kRow = std::sqrt(3.0) / 2 * kR0;

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// A hex2d plate W x (rows - 1) row spacing, bottom row held in y, top row pulled in y, an
// optional round hole (a disc void of radius a, or a polygon of hole_vertices vertices) about
// the centre site and an optional second phase.
struct Plate {
  double W_r0 = 120;
  int rows = 277;
  double hole_r0 = 0;
  int hole_vertices = 0; // 0: a disc
  std::string extra;     // more TOML (inclusions, bonds)
  std::string top_load = "type = \"velocity\"\nvy = 1.0\n";
};

std::string plate_case(const Plate& p) {
  const double W = p.W_r0 * kR0, H = (p.rows - 1) * kRow;
  const double cx = W / 2, cy = ((p.rows - 1) / 2) * kRow;
  std::ostringstream s;
  s << "[run]\nname = \"plate\"\nend_time = 1e-4\n"
    << "[lattice]\nkind = \"hex2d\"\nr0 = " << kR0 << "\nthickness = " << kR0 << "\n"
    << "[[phase]]\nname = \"steel\"\ndensity = 7800\n"
    << "[[bond]]\nname = \"steel\"\nphases = [\"steel\", \"steel\"]\np = 7\nq = 14\nk = "
       "3.4641e8\nbreak = \"never\"\n"
    << p.extra
    << "[specimen]\nphase = \"steel\"\nshape = { type = \"rectangle\", lo = [0, 0], hi = ["
    << num(W) << ", " << num(H + 1e-9) << "] }\n"; // the top row kept whatever the rounding
  if (p.hole_r0 > 0 && p.hole_vertices == 0) {
    s << "[[specimen.void]]\nshape = { type = \"disc\", center = [" << num(cx) << ", " << num(cy)
      << "], radius = " << num(p.hole_r0 * kR0) << " }\n";
  } else if (p.hole_r0 > 0) {
    s << "[[specimen.void]]\nshape = { type = \"polygon\", vertices = [";
    for (int k = 0; k < p.hole_vertices; ++k) {
      const double t = 2 * std::numbers::pi * k / p.hole_vertices;
      s << (k ? ", " : "") << "[" << num(cx + p.hole_r0 * kR0 * std::cos(t)) << ", "
        << num(cy + p.hole_r0 * kR0 * std::sin(t)) << "]";
    }
    s << "] }\n";
  }
  s << "[[group]]\nname = \"bottom\"\nregion = { type = \"rectangle\", lo = [-0.001, -0.0004], hi "
       "= ["
    << num(W + 0.001) << ", 0.0004] }\n"
    << "[[group]]\nname = \"top\"\nregion = { type = \"rectangle\", lo = [-0.001, "
    << num(H - 0.0004) << "], hi = [" << num(W + 0.001) << ", " << num(H + 0.0004) << "] }\n"
    << "[[boundary]]\ngroup = \"bottom\"\ntype = \"fixed\"\ncomponents = [\"y\"]\n"
    << "[[boundary]]\ngroup = \"top\"\n"
    << p.top_load;
  return s.str();
}

std::filesystem::path scratch(const std::string& name) {
  const auto d = std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "static_validation" / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

std::string write_case(const std::string& name, const std::string& text) {
  const auto path = scratch(name) / "case.toml";
  std::ofstream(path) << text;
  return path.string();
}

const Check* find_check(const StaticValidationResult& r, const std::string& prefix) {
  for (const Check& c : r.record.checks)
    if (c.quantity.rfind(prefix, 0) == 0)
      return &c;
  return nullptr;
}

bool all_pass(const StaticValidationResult& r) {
  for (const Check& c : r.record.checks)
    if (!c.pass)
      return false;
  return true;
}

void print(const char* what, const StaticValidationResult& r) {
  std::printf("%s: %zu particles, %zu FEM DoFs; L2 all %.4f interior %.4f, max all %.4f interior "
              "%.4f; PM %.2f s, FEM %.2f s\n",
              what, r.particles, r.fem_dofs, r.all.l2, r.interior.l2, r.all.max, r.interior.max,
              r.pm_wall_s, r.fem_wall_s);
  for (const GroupReaction& g : r.reactions)
    std::printf("  %s %s: PM %.6g N, FEM %.6g N\n", g.support ? "reaction" : "force",
                g.group.c_str(), g.pm[1], g.fem[1]);
  if (r.hole && r.hole->heywood)
    std::printf("  K_tn PM %.4f FEM %.4f Heywood %.4f Howland %.4f (d/W %.4f, %zu sites)\n",
                r.hole->kt_pm, r.hole->kt_fem, r.hole->kt_heywood, r.hole->kt_howland,
                r.hole->d / r.hole->W, r.hole->ligament_sites);
  for (const Check& c : r.record.checks)
    std::printf("  %s %s: %.5g vs %.5g, error %.3g (tol %.3g)\n", c.pass ? "pass" : "FAIL",
                c.quantity.c_str(), c.value, c.reference, c.error, c.tolerance);
}

TEST(StaticValidation, HeywoodAndHowlandFormulas) {
  EXPECT_DOUBLE_EQ(heywood_ktn(0), 3.0); // Kirsch's infinite plate
  EXPECT_DOUBLE_EQ(howland_ktn(0), 2 + 0.284 - 0.6 + 1.32);
  EXPECT_NEAR(howland_ktn(0), 3.0, 0.005);
  EXPECT_NEAR(heywood_ktn(0.5), 2.125, 1e-12);
  for (double x : {0.1, 0.2, 1.0 / 3, 0.4, 0.5}) // the stated accuracy: within 1.5 %
    EXPECT_LT(std::abs(heywood_ktn(x) / howland_ktn(x) - 1), 0.015) << x;
}

// PM vs FEM vs Howland / Heywood on a plate 120 r0 wide with a hole of radius 20 r0 (d/W = 1/3),
// 240 r0 high; the shipped case (a = 40 r0) is the same at twice the size (doc/validation.md).
TEST(StaticValidation, PlateWithHoleMatchesFemAndHeywood) {
  Plate p;
  p.hole_r0 = 20;
  const pm::CaseFile cf = pm::read_case_text(plate_case(p), "plate_hole.toml");
  StaticValidationOptions opt;
  opt.out_dir = scratch("plate_hole").string();
  opt.threads = 2;
  std::ostringstream log;
  const StaticValidationResult r = run_static_validation(cf, opt, log);
  print("plate with hole a = 20 r0", r);
  ASSERT_TRUE(r.hole && r.hole->heywood) << (r.hole ? r.hole->reason : "no hole");
  EXPECT_LT(r.interior.l2, 0.02);
  EXPECT_LT(r.interior.l2, r.all.l2); // the boundary layer is where they differ most
  EXPECT_NEAR(r.hole->d / r.hole->W, 1.0 / 3, 1e-3);
  // The FEM on the same plate against the finite-width solution (its finite length and
  // the extrapolation over the 5 r0 layer included), PM against it at its own edge a_PM.
  EXPECT_NEAR(r.hole->kt_fem, r.hole->kt_howland, 0.02 * r.hole->kt_howland);
  EXPECT_NEAR(r.hole->kt_pm, r.hole->kt_howland_pm, 0.03 * r.hole->kt_howland_pm);
  EXPECT_NEAR(r.hole->kt_pm, r.hole->kt_heywood, 0.03 * r.hole->kt_heywood);
  EXPECT_NEAR(r.hole->a_pm, r.hole->a + 0.5 * kR0, 0.01 * kR0); // first kept site at a + r0
  EXPECT_GT(r.hole->kt_pm, 2.0); // well above the plate without a hole (1 - d/W = 2/3 gross)
  // The two grips carry equal and opposite forces, in both models.
  ASSERT_EQ(r.reactions.size(), 2u);
  EXPECT_NEAR(r.reactions[0].pm[1], -r.reactions[1].pm[1], 1e-6 * std::abs(r.reactions[1].pm[1]));
  EXPECT_NEAR(r.reactions[0].fem[1], -r.reactions[1].fem[1],
              1e-6 * std::abs(r.reactions[1].fem[1]));
  EXPECT_TRUE(all_pass(r));
  // The nominal strain is the grips' relative displacement over their distance.
  const double H = (p.rows - 1) * kRow;
  EXPECT_NEAR(r.scale * 1e-4, 1e-4 * H, 1e-9 * H); // the case's direction: 1 m/s over 1e-4 s
  // Files for the report.
  for (const char* f :
       {"summary.json", "static_sites.csv", "static_reactions.csv", "static_ligament.csv"})
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(opt.out_dir) / f)) << f;
  std::ifstream js(std::filesystem::path(opt.out_dir) / "summary.json");
  const auto j = nlohmann::json::parse(js);
  EXPECT_EQ(j["kind"], "static_validation");
  EXPECT_EQ(j["tables"].size(), 1u);
  EXPECT_GE(j["fields"].size(), 1u);
}

// Two phases: a stiffer square inclusion (2 x k) across the middle of a plate without a hole.
TEST(StaticValidation, TwoPhaseSpecimenMatchesFem) {
  Plate p;
  p.W_r0 = 80;
  p.rows = 161;
  const double W = p.W_r0 * kR0, H = (p.rows - 1) * kRow;
  p.extra = "[[phase]]\nname = \"hard\"\ndensity = 7800\n"
            "[[bond]]\nname = \"hard\"\nphases = [\"hard\", \"hard\"]\np = 7\nq = 14\nk = "
            "6.9282e8\nbreak = \"never\"\n"
            "[[bond]]\nname = \"interface\"\nphases = [\"steel\", \"hard\"]\np = 7\nq = 14\nk = "
            "4.6188e8\nbreak = \"never\"\n"
            "[[specimen.inclusion]]\nphase = \"hard\"\nshape = { type = \"rectangle\", lo = [" +
            num(0.25 * W) + ", " + num(0.35 * H) + "], hi = [" + num(0.75 * W) + ", " +
            num(0.65 * H) + "] }\n";
  const pm::CaseFile cf = pm::read_case_text(plate_case(p), "two_phase.toml");
  StaticValidationOptions opt;
  opt.threads = 2;
  std::ostringstream log;
  const StaticValidationResult r = run_static_validation(cf, opt, log);
  print("two-phase plate", r);
  EXPECT_EQ(r.material_notes.size(), 2u);
  EXPECT_LT(r.interior.l2, 0.02);
  const Check* c = find_check(r, "reaction top Fy");
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->pass) << c->error;
  EXPECT_TRUE(all_pass(r));
  // The inclusion stiffens the plate: the reaction exceeds the homogeneous plate's
  // E eps W t (lower bound: the series arrangement of the soft and hard layers along y).
  const double E = 2 * 3.4641e8 / (std::sqrt(3.0) * kR0);
  EXPECT_GT(std::abs(r.reactions[1].fem[1]), 1.05 * E * 1e-4 * W * kR0);
}

// Wrong E in the FEM (x 1.1): the reactions differ by 10 % and the verdict fails; the
// command exits 8 with every file written.
TEST(StaticValidation, DeliberateMismatchFailsTheVerdict) {
  Plate p;
  p.W_r0 = 60;
  p.rows = 121;
  // no hole: at a = 10 r0 the lattice hole is too coarse for the 1 % reaction assertion
  const std::string path = write_case("mismatch", plate_case(p));
  const pm::CaseFile cf = pm::open_case_file(path);
  StaticValidationOptions opt;
  opt.fem_modulus_factor = 1.1;
  std::ostringstream log;
  const StaticValidationResult r = run_static_validation(cf, opt, log);
  print("FEM moduli x 1.1", r);
  const Check* c = find_check(r, "reaction top Fy");
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->pass);
  EXPECT_NEAR(c->error, 1 - 1 / 1.1, 0.01);
  EXPECT_FALSE(all_pass(r));

  const std::string out = (std::filesystem::path(path).parent_path() / "out").string();
  std::ostringstream o, e;
  const int code =
      run_validate_command({"static", path, "--out", out, "--fem-modulus-factor", "1.1"}, o, e);
  EXPECT_EQ(code, pm::kExitChecksFailed) << o.str() << e.str();
  EXPECT_NE(o.str().find("FAIL reaction top Fy"), std::string::npos) << o.str();
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(out) / "summary.json"));
  // Under a force instead of a displacement the wrong E shows in the displacements too.
  Plate f = p;
  f.top_load = "type = \"force\"\nfy = 1000.0\n";
  const pm::CaseFile cff = pm::read_case_text(plate_case(f), "force.toml");
  const StaticValidationResult rf = run_static_validation(cff, opt, log);
  print("force load, FEM moduli x 1.1", rf);
  EXPECT_GT(rf.interior.l2, 0.05);
  EXPECT_FALSE(find_check(rf, "L2")->pass);
  StaticValidationOptions right;
  const StaticValidationResult rr = run_static_validation(cff, right, log);
  print("force load", rr);
  EXPECT_LT(rr.interior.l2, 0.02);
}

TEST(StaticValidation, RefusesACaseWithNoStaticLoad) {
  const std::string path = std::string(PMFRAG_SOURCE_DIR) + "/cases/drop_weight_hex.toml";
  const pm::CaseFile cf = pm::open_case_file(path);
  std::ostringstream log;
  try {
    run_static_validation(cf, {}, log);
    FAIL() << "expected a CaseError";
  } catch (const pm::CaseError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no static load"), std::string::npos) << m;
    EXPECT_NE(m.find("initial_velocity"), std::string::npos) << m;
    EXPECT_NE(m.find("type = \"velocity\""), std::string::npos) << m;
    EXPECT_NE(m.find("drop_weight_hex.toml"), std::string::npos) << m;
  }
  std::ostringstream o, e;
  EXPECT_EQ(run_validate_command({"static", path}, o, e), pm::kExitCase);
  EXPECT_NE(e.str().find("no static load"), std::string::npos) << e.str();
  std::ostringstream ho, he;
  EXPECT_EQ(run_validate_command({"static", "--help"}, ho, he), pm::kExitOk);
  EXPECT_NE(ho.str().find("validate static CASE.toml"), std::string::npos);
  std::ostringstream uo, ue; // usage errors go to the caller, which points at the help
  EXPECT_THROW(run_validate_command({"static", path, "--bogus"}, uo, ue), pm::UsageError);
}

} // namespace
