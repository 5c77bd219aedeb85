// The pmfrag command line end to end: a 2-D multi-phase impact and a 3-D case run to
// completion and leave readable output; bad input gives the documented exit codes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include "pm/output/run_reader.hpp"

namespace {

const std::string kData = PMFRAG_TEST_DATA_DIR;
const std::string kOut = (std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "cli_tests").string();

// ctest runs the tests of this file in parallel processes: each test logs to its own file.
std::string log_path() {
  return kOut + "/" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".log";
}

int pmfrag(const std::string& args) {
  const std::string cmd = std::string(PMFRAG_EXE) + " " + args + " > " + log_path() + " 2>&1";
  std::filesystem::create_directories(kOut);
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string last_log() {
  std::ifstream in(log_path());
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(Cli, HelpAndUsageErrors) {
  EXPECT_EQ(pmfrag("--help"), 0);
  EXPECT_NE(last_log().find("pmfrag run CASE.toml"), std::string::npos);
  EXPECT_EQ(pmfrag(""), 1);
  EXPECT_EQ(pmfrag("run"), 1);
  EXPECT_EQ(pmfrag("run x.toml --threads zero"), 1);
  EXPECT_EQ(pmfrag("frobnicate"), 1);
}

TEST(Cli, BadCaseFileExitsWithCode2AndNamesTheLine) {
  const std::string bad = kOut + "/bad.toml";
  std::filesystem::create_directories(kOut);
  std::ofstream(bad) << "[run]\nend_time = 1e-5\n\n[lattice]\nkind = \"hex2d\"\nr0 = -1\n";
  EXPECT_EQ(pmfrag("run " + bad + " --out " + kOut), 2);
  EXPECT_NE(last_log().find(bad + ":6:"), std::string::npos) << last_log();
}

TEST(Cli, MultiPhaseImpact2DRunsEndToEnd) {
  ASSERT_EQ(pmfrag("run " + kData + "/cases/golden_impact.toml --out " + kOut +
                   " --threads 2 --overwrite --no-progress"),
            0)
      << last_log();
  const std::string log = last_log();
  EXPECT_NE(log.find("stable bound"), std::string::npos) << log;
  EXPECT_NE(log.find("balance residual"), std::string::npos) << log;
  pm::RunReader r(kOut + "/golden_impact.h5");
  EXPECT_EQ(r.dim(), 2);
  EXPECT_GE(r.frames().size(), 7u); // t = 0, 5, ..., 30 us
  EXPECT_GT(r.break_events().size(), 10u);
  const pm::SeriesRecord s = r.series();
  EXPECT_GT(s.rows, 50u);
  EXPECT_EQ(s.columns[0], "time");
  EXPECT_TRUE(std::filesystem::exists(kOut + "/golden_impact.xmf"));
  EXPECT_TRUE(std::filesystem::exists(kOut + "/golden_impact_series.csv"));
  EXPECT_NE(r.meta().case_toml.find("[resolved]"), std::string::npos);
  // A second run without --overwrite must refuse and leave the first intact.
  EXPECT_EQ(pmfrag("run " + kData + "/cases/golden_impact.toml --out " + kOut + " --no-progress"),
            4);
  pm::RunReader again(kOut + "/golden_impact.h5");
  EXPECT_EQ(again.frames().size(), r.frames().size());
}

TEST(Cli, UnstableRunStopsWithCode3AndKeepsTheLastState) {
  // The golden case at the full stable bound without compression margin, hit at 3 km/s.
  std::ifstream in(kData + "/cases/golden_impact.toml");
  std::string text(std::istreambuf_iterator<char>(in), {});
  text.replace(text.find("end_time = 3.0e-5"), 17,
               "end_time = 3.0e-5\n\n[time_step]\nsafety = 1.0\nmax_compression = 0.0");
  text.replace(text.find("vy = -300.0"), 11, "vy = -3000.0");
  std::filesystem::create_directories(kOut);
  const std::string path = kOut + "/unstable.toml";
  std::ofstream(path) << text;
  EXPECT_EQ(pmfrag("run " + path + " --out " + kOut + "/unstable --overwrite --no-progress"), 3);
  EXPECT_NE(last_log().find("run unstable"), std::string::npos) << last_log();
  pm::RunReader r(kOut + "/unstable/golden_impact.h5");
  ASSERT_GE(r.frames().size(), 2u);
  EXPECT_LT(r.frames().back().time, 3.0e-5); // the stopped state, not the end time
}

TEST(Cli, BccBlock3DRunsEndToEnd) {
  ASSERT_EQ(pmfrag("run " + kData + "/cases/small_bcc.toml --out " + kOut +
                   " --threads 2 --overwrite --no-progress"),
            0)
      << last_log();
  pm::RunReader r(kOut + "/small_bcc.h5");
  EXPECT_EQ(r.dim(), 3);
  EXPECT_GE(r.frames().size(), 5u);
  const pm::FrameRecord last = r.frame(r.frames().size() - 1);
  EXPECT_EQ(last.positions[2].size(), r.particle_count());
}

} // namespace
