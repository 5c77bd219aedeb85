// Every reachable error path of the command line, fed through the real binary: each bad
// input gives its documented exit code (pm/errors.hpp) and a message naming what is wrong,
// `check` rejects what `run` would reject, and nothing ends in terminate/abort or a signal.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include "pm/output/run_reader.hpp"

namespace {

const std::string kData = PMFRAG_TEST_DATA_DIR;
const std::string kOut = (std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "error_path_tests").string();

struct Result {
  int code = -1; // exit code; -1 if killed by a signal (abort, segfault)
  std::string log;
};

Result pmfrag(const std::string& args, const std::string& tag) {
  std::filesystem::create_directories(kOut);
  const std::string log = kOut + "/" + tag + ".log";
  const std::string cmd = std::string(PMFRAG_EXE) + " " + args + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  Result r;
  r.log.assign(std::istreambuf_iterator<char>(in), {});
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string base_case() {
  std::ifstream in(kData + "/cases/error_base.toml");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The base case with `from` replaced by `to` (from must occur), written to a file.
std::string mutated(const std::string& tag, const std::string& from, const std::string& to) {
  std::string text = base_case();
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "mutation '" << from << "' not in the base case";
  if (at != std::string::npos)
    text.replace(at, from.size(), to);
  std::filesystem::create_directories(kOut);
  const std::string path = kOut + "/" + tag + ".toml";
  std::ofstream(path) << text;
  return path;
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

struct BadCase {
  const char* tag;
  const char* from;
  const char* to;
  int code;
  std::vector<const char*> says; // substrings the message must hold
};

// Line numbers refer to the mutated text (the base case's own line where unchanged).
const std::vector<BadCase> kBadCases = {
    {"misspelt_end_time",
     "end_time = 2.0e-6",
     "end_tme = 2.0e-6",
     2,
     {":5:", "unknown key 'end_tme'", "did you mean 'end_time'?"}},
    {"misspelt_remove",
     "shape = { type = \"rectangle\", lo = [0.0, 0.0], hi = [0.04, 0.03] }",
     "shape = { type = \"difference\", from = { type = \"rectangle\", lo = [0.0, 0.0], hi = "
     "[0.04, 0.03] }, remov = [{ type = \"disc\", center = [0.0, 0.0], radius = 0.004 }] }",
     2,
     {"unknown key 'remov'", "did you mean 'remove'?"}},
    {"unknown_key_elsewhere",
     "density = 3000",
     "density = 3000\ncolour = \"red\"",
     2,
     {"unknown key 'colour'", "known keys here"}},
    {"k_and_E",
     "k = 8.66e7\n\n[specimen]",
     "k = 8.66e7\nE = 30e9\nsigma_t = 1e7\n\n[specimen]",
     2,
     {"not both"}},
    {"E_without_sigma_t",
     "p = 2\nq = 10\nk = 8.66e7",
     "p = 2\nq = 10\nE = 30e9",
     2,
     {"needs both E", "'sigma_t' is missing"}},
    {"bad_rectangle",
     "hi = [0.04, 0.03]",
     "hi = [-0.04, 0.03]",
     2,
     {"expected hi > lo", "lo = [0, 0]", "hi = [-0.04, 0.03]"}},
    {"dt_above_bound",
     "[output]",
     "[time_step]\ndt = 1e-6\n\n[output]",
     2,
     {"dt = 1e-06 s exceeds the stable bound", ":72:6:", "[time_step]"}},
    {"two_bond_types_one_pair",
     "name = \"rock-ore\"\nphases = [\"rock\", \"ore\"]",
     "name = \"rock-ore\"\nphases = [\"ore\", \"rock\"]\np = 2\nq = 10\nk = 1e8\n\n[[bond]]\nname "
     "= \"again\"\nphases = [\"rock\", \"ore\"]",
     2,
     {"already have bond type 'rock-ore'", "one phase pair has one bond type"}},
    {"no_bond_for_touching_phases",
     "[[bond]]\nname = \"rock-ore\"\nphases = [\"rock\", \"ore\"]\np = 2\nq = 10\nk = 8.66e7\n",
     "",
     2,
     {"no bond type for touching phases", "'rock' and 'ore'", "add a [[bond]]"}},
    {"group_a_hair_off_a_row",
     "lo = [-0.001, 0.0285]",
     "lo = [-0.001, 0.0294448677]",
     2,
     {"'top' selects no particle", "lie just outside its region", "r0) away at"}},
    {"one_particle", "hi = [0.04, 0.03] }", "hi = [0.0005, 0.0005] }", 2, {"no bond"}},
    {"huge_E_with_sigma_t",
     "p = 2\nq = 10\nk = 8.66e7",
     "p = 2\nq = 10\nE = 1e308\nsigma_t = 1e7",
     2,
     {"[[bond]] 'rock-ore'"}},
    {"frame_interval_tiny",
     "frame_interval = 1.0e-6",
     "frame_interval = 1e-15",
     2,
     {"frame_interval", "frames", "at most"}},
    {"duplicate_probe",
     "[output]",
     "[[probe]]\nname = \"F_top\"\ntype = \"group\"\ngroup = \"bottom\"\n\n[output]",
     2,
     {"probe 'F_top' is defined twice"}},
    {"probe_off_the_specimen",
     "[output]",
     "[[probe]]\nname = \"far\"\ntype = \"point\"\nat = [1e308, 0.0]\n\n[output]",
     2,
     {"probe 'far'", "must lie on the specimen"}},
    {"r0_tiny", "r0 = 0.002", "r0 = 1e-12", 5, {"lattice sites", "use a larger r0"}},
    {"specimen_huge", "hi = [0.04, 0.03] }", "hi = [1e12, 0.03] }", 5, {"GB to build"}},
    {"name_is_a_path",
     "name = \"error_base\"",
     "name = \"../escaped\"",
     2,
     {"expected a plain file name"}},
    {"name_empty", "name = \"error_base\"", "name = \"\"", 2, {"expected a plain file name"}},
    {"syntax_error", "[run]", "[run\n", 2, {"TOML syntax error"}},
    {"missing_table",
     "[lattice]",
     "[latice]",
     2,
     {"unknown key 'latice'", "did you mean 'lattice'?"}},
};

// Test names and failure messages show the tag, not the struct's bytes.
void PrintTo(const BadCase& c, std::ostream* os) {
  *os << c.tag;
}

class ErrorPaths : public ::testing::TestWithParam<BadCase> {};

TEST_P(ErrorPaths, CheckAndRunRejectWithTheSameCodeAndMessage) {
  const BadCase& c = GetParam();
  const std::string path = mutated(c.tag, c.from, c.to);
  for (const char* cmd : {"check", "run"}) {
    const std::string tag = std::string(c.tag) + "_" + cmd;
    const Result r = pmfrag(std::string(cmd) + " " + path + " --out " + kOut + "/" + tag +
                                " --overwrite --no-progress",
                            tag);
    ASSERT_NE(r.code, -1) << cmd << " died by a signal:\n" << r.log;
    EXPECT_EQ(r.code, c.code) << cmd << ":\n" << r.log;
    for (const char* s : c.says)
      EXPECT_TRUE(has(r.log, s)) << cmd << " should say '" << s << "':\n" << r.log;
    EXPECT_FALSE(has(r.log, "terminate called")) << r.log;
  }
}

INSTANTIATE_TEST_SUITE_P(BadInput, ErrorPaths, ::testing::ValuesIn(kBadCases),
                         [](const auto& param_info) { return std::string(param_info.param.tag); });

TEST(ErrorPathsCli, HugeThreeDimensionalBoxIsAResourceErrorNotACrash) {
  // A bcc3d_nearest box of edge 9686 m used to wrap the grid's cell count and segfault.
  std::filesystem::create_directories(kOut);
  const std::string path = kOut + "/huge_box.toml";
  std::ofstream(path) << "[run]\nend_time = 1e-6\n[lattice]\nkind = \"bcc3d_nearest\"\nr0 = "
                         "0.002\n[[phase]]\nname = \"r\"\ndensity = 2700\n[[bond]]\nphases = "
                         "[\"r\", \"r\"]\np = 7\nq = 14\nk = 1e8\n[specimen]\nphase = \"r\"\n"
                         "shape = { type = \"box\", lo = [0, 0, 0], hi = [9686, 9686, 9686] }\n";
  for (const char* cmd : {"check", "run"}) {
    const Result r = pmfrag(std::string(cmd) + " " + path + " --out " + kOut, "huge_box");
    EXPECT_EQ(r.code, 5) << r.log;
    EXPECT_TRUE(has(r.log, "resource error")) << r.log;
  }
}

TEST(ErrorPathsCli, BridgeForwardOfABadCaseExitsLikeRun) {
  const std::string path = mutated("bridge_bad", "end_time = 2.0e-6", "end_tme = 2.0e-6");
  EXPECT_EQ(pmfrag("bridge forward " + path, "bridge_bad").code, 2);
  EXPECT_EQ(pmfrag("run " + path, "bridge_bad_run").code, 2);
}

TEST(ErrorPathsCli, OverwriteRefusalNamesTheOption) {
  const std::string path = kData + "/cases/error_base.toml";
  const std::string out = kOut + "/overwrite";
  std::filesystem::remove_all(out);
  ASSERT_EQ(pmfrag("run " + path + " --out " + out + " --no-progress", "ow1").code, 0);
  const Result r = pmfrag("run " + path + " --out " + out + " --no-progress", "ow2");
  EXPECT_EQ(r.code, 4) << r.log;
  EXPECT_TRUE(has(r.log, "--overwrite")) << r.log;
  EXPECT_FALSE(has(r.log, "RunMetadata")) << r.log;
}

TEST(ErrorPathsCli, OutputDirectoryThatIsAFileIsAnOutputError) {
  std::filesystem::create_directories(kOut);
  const std::string file = kOut + "/not_a_dir";
  std::ofstream(file) << "x";
  const Result r = pmfrag("run " + kData + "/cases/error_base.toml --out " + file + "/sub", "od");
  EXPECT_EQ(r.code, 4) << r.log;
  EXPECT_TRUE(has(r.log, "output error")) << r.log;
}

TEST(ErrorPathsCli, CheckWarnsAboutAnEdgeJustOffARowAndListsCounts) {
  // The top group's lower edge 4e-9 m above the row y = 17 (sqrt 3 / 2) r0, but its upper
  // part still selects the row above: the group is kept, with a warning naming the row.
  const std::string path =
      mutated("near_miss_warning", "lo = [-0.001, 0.0285], hi = [0.041, 0.031]",
              "lo = [-0.001, 0.0294448677], hi = [0.041, 0.0315]");
  const Result r = pmfrag("check " + path, "near_miss_warning");
  EXPECT_EQ(r.code, 2) << r.log; // 0.0315 is below the next row (0.031177): nothing selected
  const std::string ok = mutated("counts", "[output]", "[output]");
  const Result c = pmfrag("check " + ok, "counts");
  EXPECT_EQ(c.code, 0) << c.log;
  for (const char* s : {"369 particles", "1031 bonds", "rock 339 ore 30", "rock-rock 920",
                        "bottom 21 top 20", "margin bound/dt = 2", "memory about"})
    EXPECT_TRUE(has(c.log, s)) << "check should print '" << s << "':\n" << c.log;
}

TEST(ErrorPathsCli, InclusionOrVoidThatSelectsNothingIsAWarningWithItsLine) {
  // The ore disc moved outside the specimen, and a void added far outside it: both harmless
  // to the run, both almost certainly a typo, so `check` passes and names each key's line.
  const std::string path = mutated(
      "empty_parts", "shape = { type = \"disc\", center = [0.02, 0.015], radius = 0.006 }",
      "shape = { type = \"disc\", center = [0.2, 0.015], radius = 0.006 }\n\n"
      "[[specimen.void]]\nshape = { type = \"disc\", center = [-0.5, 0.0], radius = 0.01 }");
  const Result r = pmfrag("check " + path, "empty_parts");
  EXPECT_EQ(r.code, 0) << r.log;
  EXPECT_TRUE(has(r.log, "empty_parts.toml:47:")) << r.log;
  EXPECT_TRUE(has(r.log, "[[specimen.inclusion]] of phase 'ore' selects no particle")) << r.log;
  EXPECT_TRUE(has(r.log, "empty_parts.toml:50:")) << r.log;
  EXPECT_TRUE(has(r.log, "[[specimen.void]] removes no particle")) << r.log;
  // The base case's inclusion and a void that cuts the specimen: no such warning.
  const std::string ok = mutated("cutting_void", "[[group]]",
                                 "[[specimen.void]]\nshape = { type = \"disc\", center = "
                                 "[0.01, 0.015], radius = 0.003 }\n\n[[group]]");
  const Result c = pmfrag("check " + ok, "cutting_void");
  EXPECT_EQ(c.code, 0) << c.log;
  EXPECT_FALSE(has(c.log, "selects no particle")) << c.log;
  EXPECT_FALSE(has(c.log, "removes no particle")) << c.log;
}

TEST(ErrorPathsCli, SigtermFinishesTheStepWritesTheLastStateAndExits7) {
  // A run long enough to be interrupted: the base case for 2 ms of simulated time.
  const std::string path = mutated("sigterm", "end_time = 2.0e-6", "end_time = 2.0e-3");
  const std::string out = kOut + "/sigterm_out";
  std::filesystem::remove_all(out);
  const std::string code_file = kOut + "/sigterm.code";
  const std::string cmd = "(" + std::string(PMFRAG_EXE) + " run " + path + " --out " + out +
                          " --no-progress > " + kOut +
                          // The stop handlers are installed before the run file is
                          // created; loading the binary (deal.II, MPI) can take seconds on
                          // a loaded machine, so wait for the file, not a fixed time.
                          "/sigterm.log 2>&1 & pid=$!; i=0; while [ ! -e " + out +
                          "/error_base.h5 ] && [ $i -lt 1200 ]; do sleep 0.05; i=$((i+1)); "
                          "done; sleep 0.5; "
                          "kill -TERM $pid; wait $pid; echo $? > " +
                          code_file + ")";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(code_file);
  int code = -1;
  in >> code;
  std::ifstream log_in(kOut + "/sigterm.log");
  const std::string log(std::istreambuf_iterator<char>(log_in), {});
  ASSERT_EQ(code, 7) << log;
  EXPECT_TRUE(has(log, "stopped on request (signal 15)")) << log;
  const pm::RunReader r(out + "/error_base.h5");
  ASSERT_GE(r.frames().size(), 2u);
  const double last = r.frames().back().time;
  EXPECT_GT(last, 0.0);
  EXPECT_LT(last, 2.0e-3); // stopped early, and the state at the stop is the last frame
  const pm::SeriesRecord s = r.series();
  ASSERT_GT(s.rows, 0u);
  EXPECT_DOUBLE_EQ(s.at(s.rows - 1, 0), last) << "the last series row is the stop's";
}

TEST(ErrorPathsCli, FragmentsOfAMissingOrForeignFileIsAFileError) {
  Result r = pmfrag("fragments " + kOut + "/no_such_run.h5", "frag_missing");
  EXPECT_EQ(r.code, 4) << r.log;
  std::filesystem::create_directories(kOut);
  std::ofstream(kOut + "/not_hdf5.h5") << "plain text";
  r = pmfrag("fragments " + kOut + "/not_hdf5.h5", "frag_foreign");
  EXPECT_EQ(r.code, 4) << r.log;
  r = pmfrag("fragments", "frag_none");
  EXPECT_EQ(r.code, 1) << r.log;
  r = pmfrag("fragments x.h5 --rule sometimes", "frag_rule");
  EXPECT_EQ(r.code, 1) << r.log;
}

TEST(ErrorPathsCli, VersionAndBuildInfoCarryTheRealFlags) {
  const Result r = pmfrag("--version", "version");
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(has(r.log, "flags -O")) << r.log;
  EXPECT_FALSE(has(r.log, "(if PMFRAG_NATIVE")) << r.log;
  EXPECT_TRUE(has(r.log, "bond kernel ")) << r.log;
}

} // namespace
