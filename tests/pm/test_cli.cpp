// The pmfrag command line end to end: a 2-D multi-phase impact and a 3-D case run to
// completion and leave readable output; bad input gives the documented exit codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include "apps/command_table.hpp"
#include "pm/output/run_reader.hpp"

namespace {

const std::string kData = PMFRAG_TEST_DATA_DIR;
const std::string kOut = (std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "cli_tests").string();

// ctest runs the tests of this file in parallel processes: each test logs to its own file.
std::string log_path() {
  std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::replace(name.begin(), name.end(), '/', '_'); // parameterised tests: "Name/3"
  return kOut + "/" + name + ".log";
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

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Runs pmfrag with standard output and standard error kept apart.
struct Outcome {
  int code;
  std::string out, err;
};
Outcome pmfrag_split(const std::string& args) {
  std::filesystem::create_directories(kOut);
  const std::string out = log_path() + ".out", err = log_path() + ".err";
  const std::string cmd = std::string(PMFRAG_EXE) + " " + args + " > " + out + " 2> " + err;
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out), read_file(err)};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Writes `text` as a case file in the test folder and returns its path.
std::string write_case(const std::string& name, const std::string& text) {
  std::filesystem::create_directories(kOut);
  const std::string path = kOut + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string golden_text() {
  return read_file(kData + "/cases/golden_impact.toml");
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos)
    text.replace(at, from.size(), to);
  return text;
}

int line_of(const std::string& path, const std::string& needle) {
  std::ifstream in(path);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (contains(line, needle))
      return n;
  return -1;
}

#ifndef PMFRAG_TEST_WITH_FEM
#define PMFRAG_TEST_WITH_FEM 0
#endif

TEST(Cli, HelpAndUsageErrors) {
  EXPECT_EQ(pmfrag("--help"), 0);
  EXPECT_NE(last_log().find("pmfrag run CASE.toml"), std::string::npos);
  EXPECT_EQ(pmfrag(""), 1);
  EXPECT_EQ(pmfrag("run"), 1);
  EXPECT_EQ(pmfrag("run x.toml --threads zero"), 1);
  EXPECT_EQ(pmfrag("frobnicate"), 1);
}

// Every entry of the one usage table (one test per entry, so ctest runs them in parallel):
// `pmfrag WORDS --help` (and -h, and `pmfrag help WORDS`) prints it to standard output with
// exit 0, and `pmfrag --help` holds its block; the help names every option its parser
// accepts; the parser knows each of those options; an unknown option points at that help.
class CliHelp : public ::testing::TestWithParam<std::size_t> {};

TEST_P(CliHelp, ComesFromTheTableAndNamesEveryOption) {
  const pmfrag_app::CommandUsage& c = pmfrag_app::command_table()[GetParam()];
  // GOMP_SPINCOUNT set: no re-execution for the default wait policy (half the start-up).
  ::setenv("GOMP_SPINCOUNT", "20000", 0);
  const std::string pm;
  const std::string& block = pmfrag_app::block_owner(c).block;
  EXPECT_TRUE(contains(pmfrag_split(pm + "--help").out, block));
  const Outcome help = pmfrag_split(pm + c.words + " --help");
  EXPECT_EQ(help.code, 0) << help.err;
  EXPECT_TRUE(help.err.empty()) << help.err;
  EXPECT_TRUE(contains(help.out, block)) << help.out;
  EXPECT_EQ(pmfrag_split(pm + c.words + " -h").out, help.out);
  EXPECT_EQ(pmfrag_split(pm + "help " + c.words).out, help.out);
  if (c.needs_fem && !PMFRAG_TEST_WITH_FEM)
    return; // the block only, and a note that the FEM is not built
  EXPECT_TRUE(contains(help.out, "pmfrag " + c.words)) << help.out;
  for (const std::string& option : c.options) {
    EXPECT_TRUE(contains(help.out, option + " ") || contains(help.out, option + "\n") ||
                contains(help.out, option + "]") || contains(help.out, option + "="))
        << c.words << " --help does not name " << option << ":\n"
        << help.out;
    const Outcome given = pmfrag_split(pm + c.words + " " + option);
    EXPECT_FALSE(contains(given.err, "unknown option"))
        << c.words << " " << option << ": " << given.err;
  }
  if (c.words == "--version")
    return;
  const Outcome bad = pmfrag_split(pm + c.words + " --no-such-option 1");
  EXPECT_EQ(bad.code, 1) << bad.err;
  EXPECT_TRUE(contains(bad.err, "pmfrag " + c.words + ": ")) << bad.err;
  EXPECT_TRUE(contains(bad.err, "(see pmfrag " + c.words + " --help)")) << bad.err;
}

INSTANTIATE_TEST_SUITE_P(Table, CliHelp,
                         ::testing::Range(std::size_t(0), pmfrag_app::command_table().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& entry) {
                           std::string name;
                           for (char ch : pmfrag_app::command_table()[entry.param].words)
                             if (std::isalnum(static_cast<unsigned char>(ch)))
                               name += ch;
                             else if (ch == ' ' || (ch == '-' && !name.empty()))
                               name += '_';
                           return name;
                         });

TEST(Cli, UsageErrorsPointAtTheHelpThatListsTheOption) {
  EXPECT_EQ(pmfrag_split("help frobnicate").code, 1);
  Outcome r = pmfrag_split("bridge forward --foo 1");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.err, "pmfrag bridge forward: unknown option '--foo' (see pmfrag bridge "
                              "forward --help)"))
      << r.err;
  r = pmfrag_split("run x.toml --threads zero");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.err, "(see pmfrag run --help)")) << r.err;
  r = pmfrag_split("frobnicate");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.err, "unknown command 'frobnicate' (see pmfrag --help)")) << r.err;
  r = pmfrag_split("report");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.err, "(see pmfrag report --help)")) << r.err;
}

// `fragments` on a folder, a text file or an HDF5 file that is not a run file: exit 4 with
// the path and what was expected, and nothing from the HDF5 library's error stack.
TEST(Cli, FragmentsOfSomethingNotARunFileIsAFileError) {
  std::filesystem::create_directories(kOut + "/not_a_run");
  const std::string text = write_case("not_a_run.h5", "plain text\n");
  for (const std::string& path : {kOut + "/not_a_run", text, kOut + "/no_such_run.h5"}) {
    const Outcome r = pmfrag_split("fragments " + path);
    EXPECT_EQ(r.code, 4) << path << ": " << r.err;
    EXPECT_TRUE(contains(r.err, path)) << r.err;
    EXPECT_TRUE(contains(r.err, "run file")) << r.err;
    EXPECT_FALSE(contains(r.err, "HDF5-DIAG")) << r.err;
  }
  EXPECT_TRUE(contains(pmfrag_split("fragments " + kOut + "/not_a_run").err, "is a directory"));
}

// `check` reports every independent problem of a case in one pass, each with its file:line:
// four keys in four sections, then (on a case whose keys are right) three model problems.
TEST(Cli, CheckReportsEveryIndependentProblemAtOnce) {
  std::string text = golden_text();
  text = replaced(text, "r0 = 0.002", "r0 = -0.002");
  text = replaced(text, "density = 2700\n\n[[phase]]", "density = \"heavy\"\n\n[[phase]]");
  text = replaced(text, "vy = -300.0", "vy = -300.0\nvw = 1.0");
  text = replaced(text, "series_interval = 5.0e-7", "series_interval = -5.0e-7");
  const std::string bad = write_case("four_problems.toml", text);
  Outcome r = pmfrag_split("check " + bad);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "4 problems:")) << r.err;
  for (const char* needle : {"r0 = -0.002", "\"heavy\"", "vw = 1.0", "series_interval"})
    EXPECT_TRUE(contains(r.err, bad + ":" + std::to_string(line_of(bad, needle)) + ":"))
        << needle << " (line " << line_of(bad, needle) << ") not named:\n"
        << r.err;

  // The keys are right, the model is not: an empty group, a probe off the specimen, too
  // many series rows.
  text = golden_text();
  text = replaced(text, "lo = [-0.001, -0.001], hi = [0.081, 0.001]",
                  "lo = [-0.001, -0.031], hi = [0.081, -0.03]");
  text = replaced(text, "[contacts]",
                  "[[probe]]\nname = \"far\"\ntype = \"point\"\nat = [5.0, 5.0]\n\n[contacts]");
  text = replaced(text, "series_interval = 5.0e-7", "series_interval = 1.0e-15");
  const std::string model = write_case("three_model_problems.toml", text);
  r = pmfrag_split("check " + model);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "3 problems:")) << r.err;
  for (const char* needle : {"lo = [-0.001, -0.031]", "name = \"far\"", "series_interval"})
    EXPECT_TRUE(contains(r.err, model + ":" + std::to_string(line_of(model, needle)) + ":"))
        << needle << " (line " << line_of(model, needle) << ") not named:\n"
        << r.err;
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
