// The one way into a case (open/open_case.hpp): every stored case (a run file's
// /meta/case_toml, a checkpoint's case) is valid TOML that opens again to the same model, and
// a run whose bonds are given by targets (E, sigma_t) resumes from a real checkpoint bitwise.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <toml++/toml.h>

#include "open/open_case.hpp"
#include "pm/errors.hpp"
#include "pm/output/checkpoint_file.hpp"
#include "pm/output/run_reader.hpp"
#include "pm/run/runner.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kData = PMFRAG_TEST_DATA_DIR;
const fs::path kOut = fs::path(PMFRAG_TEST_OUT_DIR) / "open_case_tests";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// small_pull with its bond given by targets: the bridge calibrates k and a critical stretch.
// 4e-6 s so the strip breaks nothing and the run takes a fraction of a second.
std::string target_case() {
  std::string text = read_text(kData + "/cases/small_pull.toml");
  const std::string law = "p = 7\nq = 14\nk = 8.66e7\nbreak = \"peak\"\n";
  text.replace(text.find(law), law.size(), "p = 7\nq = 14\nE = 5.0e10\nsigma_t = 1.0e7\n");
  const std::string end = "end_time = 2.0e-5";
  text.replace(text.find(end), end.size(), "end_time = 4.0e-6");
  const std::string frames = "frame_interval = 5.0e-6";
  text.replace(text.find(frames), frames.size(), "frame_interval = 1.0e-6");
  return text;
}

// The stored text must parse as TOML on its own and open to the same bonds and dt.
void expect_stored_case_reopens(const std::string& stored, const pm::RunPlan& original) {
  ASSERT_NO_THROW((void)toml::parse(stored)) << stored;
  const pm::RunPlan again = pm::open_plan_text(stored, "stored.toml");
  EXPECT_EQ(again.time_step.dt, original.time_step.dt);
  EXPECT_EQ(again.steps, original.steps);
  EXPECT_EQ(again.counts.bonds, original.counts.bonds);
  const auto& a = again.simulation->model().classes.classes;
  const auto& b = original.simulation->model().classes.classes;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t c = 0; c < a.size(); ++c) {
    EXPECT_EQ(a[c].law.G, b[c].law.G) << "class " << c;
    EXPECT_EQ(a[c].law.H, b[c].law.H) << "class " << c;
    EXPECT_EQ(a[c].break_length, b[c].break_length) << "class " << c;
  }
  // Stored again, the text is the same: nothing accumulates over restarts.
  EXPECT_EQ(pm::resolved_case_toml(again, 1), pm::resolved_case_toml(original, 1));
}

TEST(OpenCase, FileTextAndTableOpenTheSameResolvedCase) {
  const std::string path = kData + "/fem/calibration_rect.toml"; // bonds by E and sigma_t
  const pm::CaseFile f = pm::open_case_file(path);
  const pm::CaseFile t = pm::open_case_text(read_text(path), path);
  const pm::CaseFile d = pm::open_case_table(toml::parse_file(path), path);
  for (const pm::CaseFile* cf : {&f, &t, &d}) {
    ASSERT_EQ(cf->model.bond_types.size(), 1u);
    EXPECT_FALSE(cf->model.bond_types[0].target.has_value()); // resolved by the bridge
    ASSERT_TRUE(cf->model.bond_types[0].nearest.k.has_value());
    EXPECT_EQ(*cf->model.bond_types[0].nearest.k, *f.model.bond_types[0].nearest.k);
    EXPECT_EQ(cf->resolved_toml, f.resolved_toml);
  }
  // k = sqrt(3) E t / 2 for hex2d (doc/bridge.md).
  EXPECT_NEAR(*f.model.bond_types[0].nearest.k, std::sqrt(3.0) / 2 * 5e10 * 0.002, 1e-9 * 8.66e7);
  EXPECT_THROW((void)pm::open_case_text("[run]\nend_time = 1\n", "x.toml"), pm::CaseError);
}

// The stored case of every small test case and of a target-bond case (whose bond tables
// [resolved.bonds."NAME"] once collided with the count `bonds = N` of [resolved]).
TEST(OpenCase, EveryStoredCaseIsValidTomlThatOpensToTheSameModel) {
  std::vector<std::pair<std::string, std::string>> cases = {{"targets.toml", target_case()}};
  for (const char* name : {"small_pull", "golden_impact", "paraview_2d", "paraview_3d"})
    cases.emplace_back(name, read_text(kData + "/cases/" + name + ".toml"));
  for (const auto& [name, text] : cases) {
    SCOPED_TRACE(name);
    const pm::RunPlan plan = pm::open_plan_text(text, kData + "/cases/" + name);
    const std::string stored = pm::resolved_case_toml(plan, 2);
    expect_stored_case_reopens(stored, plan);
    const toml::table t = toml::parse(stored);
    EXPECT_EQ(t["resolved"]["steps"].value<std::int64_t>(), std::int64_t(plan.steps));
    EXPECT_EQ(t["resolved"]["intact_bonds"].value<std::int64_t>(), std::int64_t(plan.counts.bonds));
  }
}

void expect_same_frame(const pm::FrameRecord& a, const pm::FrameRecord& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time, b.time);
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(a.positions[d], b.positions[d]) << "positions, component " << d;
    EXPECT_EQ(a.velocities[d], b.velocities[d]) << "velocities, component " << d;
  }
  EXPECT_EQ(a.damage, b.damage);
}

TEST(OpenCase, TargetBondRunResumesFromARealCheckpointBitwise) {
  for (const char* d : {"whole", "checkpointed"}) // each test its own folders (ctest -j)
    fs::remove_all(kOut / d);
  fs::create_directories(kOut);
  const std::string text = target_case();
  const std::string case_path = (kOut / "targets.toml").string();
  std::ofstream(case_path) << text;
  pm::RunOptions o;
  o.progress = false;
  std::ostringstream log;

  o.out_dir = (kOut / "whole").string();
  pm::RunPlan whole = pm::open_plan_file(case_path);
  pm::run(whole, o, log);

  // The same run with checkpoints every 1.5e-6 s: the file holds the one at 3e-6 s.
  o.out_dir = (kOut / "checkpointed").string();
  o.checkpoint_every = 1.5e-6;
  pm::RunPlan first = pm::open_plan_file(case_path);
  const pm::RunSummary s = pm::run(first, o, log);
  ASSERT_EQ(s.checkpoints, 2u) << log.str();

  // Both stored cases are valid TOML that open again to the same model.
  const pm::CheckpointData ck = pm::read_checkpoint(s.checkpoint_path);
  expect_stored_case_reopens(ck.case_toml, first);
  expect_stored_case_reopens(pm::RunReader(s.output_path).meta().case_toml, first);

  pm::ResumedPlan r = pm::resume_plan(s.checkpoint_path);
  EXPECT_EQ(r.at.step, ck.simulation.state.step);
  EXPECT_GT(r.at.step, 0u);
  EXPECT_LT(r.at.step, whole.steps);
  EXPECT_EQ(r.plan.simulation->state().time, ck.simulation.state.time);
  EXPECT_EQ(r.at.run_file, s.output_path);
  EXPECT_EQ(r.at.run_file_stem, "small_pull_from_step" + std::to_string(r.at.step));
  pm::RunOptions ro;
  ro.progress = false;
  ro.out_dir.clear(); // beside the checkpoint
  pm::set_resume_options(r.at, ro);
  EXPECT_EQ(ro.out_dir, (kOut / "checkpointed").string());
  pm::run(r.plan, ro, log);

  const pm::RunReader a((kOut / "whole" / "small_pull.h5").string());
  const pm::RunReader b((kOut / "checkpointed" / (r.at.run_file_stem + ".h5")).string());
  ASSERT_FALSE(b.frames().empty());
  expect_same_frame(a.frame(a.frames().size() - 1), b.frame(b.frames().size() - 1));
  // The restarted run's stored case is TOML too, restart keys included.
  const toml::table t = toml::parse(b.meta().case_toml);
  EXPECT_EQ(t["resolved"]["restarted_from"].value<std::string>(), s.checkpoint_path);
  EXPECT_EQ(t["resolved"]["restart_step"].value<std::int64_t>(), std::int64_t(r.at.step));
}

// restarted_from is written into the stored case: a checkpoint path with quotes and a
// backslash must stay a TOML string that reads back as the path.
TEST(OpenCase, ARestartFromAnOddlyNamedFolderStoresValidToml) {
  const fs::path dir = kOut / "odd \"name\" \\ dir";
  fs::remove_all(dir);
  fs::create_directories(dir);
  pm::RunOptions o;
  o.progress = false;
  o.out_dir = dir.string();
  o.checkpoint_every = 2e-6;
  std::ostringstream log;
  pm::RunPlan plan = pm::open_plan_text(target_case(), kData + "/cases/targets.toml");
  const pm::RunSummary s = pm::run(plan, o, log);
  ASSERT_GE(s.checkpoints, 1u) << log.str();
  pm::ResumedPlan r = pm::resume_plan(s.checkpoint_path);
  pm::RunOptions ro;
  ro.progress = false;
  ro.out_dir.clear();
  pm::set_resume_options(r.at, ro);
  const pm::RunSummary s2 = pm::run(r.plan, ro, log);
  const std::string stored = pm::RunReader(s2.output_path).meta().case_toml;
  const toml::table t = toml::parse(stored);
  EXPECT_EQ(t["resolved"]["restarted_from"].value<std::string>(), s.checkpoint_path);
  EXPECT_NO_THROW((void)pm::open_plan_text(stored, kData + "/cases/targets.toml"));
}

TEST(OpenCase, ACheckpointIsRefusedAsACheckpointNotACase) {
  fs::create_directories(kOut);
  const std::string path = (kOut / "not_a_checkpoint.h5").string();
  std::ofstream(path) << "not hdf5";
  EXPECT_THROW((void)pm::resume_plan(path), pm::OutputError);
}

} // namespace
