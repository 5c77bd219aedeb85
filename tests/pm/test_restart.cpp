// Checkpoint/restart through the real binary: a run restarted from a mid-run checkpoint, on
// another thread count, ends bitwise where the uninterrupted run ends, with the same break
// events and series rows after the checkpoint; foreign files are refused, not misread.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include "pm/output/checkpoint_file.hpp"
#include "pm/output/run_reader.hpp"

namespace {

const std::string kData = PMFRAG_TEST_DATA_DIR;
const std::string kOut = (std::filesystem::path(PMFRAG_TEST_OUT_DIR) / "restart_tests").string();

int pmfrag(const std::string& args, const std::string& tag) {
  std::filesystem::create_directories(kOut);
  const std::string cmd =
      std::string(PMFRAG_EXE) + " " + args + " > " + kOut + "/" + tag + ".log 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string log_of(const std::string& tag) {
  std::ifstream in(kOut + "/" + tag + ".log");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void expect_same_frame(const pm::FrameRecord& a, const pm::FrameRecord& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time, b.time);
  for (int d = 0; d < 3; ++d) {
    EXPECT_EQ(a.positions[d], b.positions[d]) << "positions, component " << d;
    EXPECT_EQ(a.velocities[d], b.velocities[d]) << "velocities, component " << d;
    EXPECT_EQ(a.forces[d], b.forces[d]) << "forces, component " << d;
  }
  EXPECT_EQ(a.damage, b.damage);
}

// Runs `name` (a case of tests/data/cases) uninterrupted on 2 threads and with checkpoints
// every `every` seconds, restarts the last checkpoint on 1 thread and compares.
void expect_bitwise_restart(const std::string& name, const std::string& every) {
  const std::string c = kData + "/cases/" + name + ".toml";
  const std::string a_dir = kOut + "/" + name + "_a", b_dir = kOut + "/" + name + "_b",
                    c_dir = kOut + "/" + name + "_c";
  for (const std::string& d : {a_dir, b_dir, c_dir})
    std::filesystem::remove_all(d);
  ASSERT_EQ(pmfrag("run " + c + " --out " + a_dir + " --threads 2 --no-progress", name + "_a"), 0)
      << log_of(name + "_a");
  ASSERT_EQ(pmfrag("run " + c + " --out " + b_dir + " --threads 2 --no-progress " +
                       "--checkpoint-every " + every,
                   name + "_b"),
            0)
      << log_of(name + "_b");
  const std::string ck = b_dir + "/" + name + ".checkpoint.h5";
  ASSERT_TRUE(std::filesystem::exists(ck)) << log_of(name + "_b");
  const pm::CheckpointData data = pm::read_checkpoint(ck);
  const std::uint64_t k = data.simulation.state.step;
  const double tk = data.simulation.state.time;
  ASSERT_GT(k, 0u);
  // Restart on one thread into its own folder.
  ASSERT_EQ(
      pmfrag("run --restart " + ck + " --out " + c_dir + " --threads 1 --no-progress", name + "_c"),
      0)
      << log_of(name + "_c");
  const pm::RunReader a(a_dir + "/" + name + ".h5");
  const pm::RunReader r(c_dir + "/" + name + "_from_step" + std::to_string(k) + ".h5");
  ASSERT_FALSE(r.frames().empty());
  expect_same_frame(a.frame(a.frames().size() - 1), r.frame(r.frames().size() - 1));

  // Break events after the checkpoint, in the same order with the same fields.
  std::vector<pm::BreakEvent> tail;
  for (const pm::BreakEvent& e : a.break_events())
    if (e.step > k)
      tail.push_back(e);
  const std::vector<pm::BreakEvent> got = r.break_events();
  ASSERT_EQ(got.size(), tail.size());
  ASSERT_GT(tail.size(), 0u) << "the case should break bonds after the checkpoint";
  for (std::size_t q = 0; q < tail.size(); ++q) {
    EXPECT_EQ(got[q].step, tail[q].step);
    EXPECT_EQ(got[q].i, tail[q].i);
    EXPECT_EQ(got[q].j, tail[q].j);
    EXPECT_EQ(got[q].energy, tail[q].energy);
  }
  // Series rows after the checkpoint, bitwise.
  const pm::SeriesRecord sa = a.series(), sr = r.series();
  ASSERT_EQ(sa.columns, sr.columns);
  std::size_t first = 0;
  while (first < sa.rows && sa.at(first, 0) <= tk * (1 + 1e-12))
    ++first;
  ASSERT_EQ(sr.rows, sa.rows - first);
  for (std::size_t row = 0; row < sr.rows; ++row)
    for (std::size_t col = 0; col < sa.columns.size(); ++col)
      ASSERT_EQ(sr.at(row, col), sa.at(first + row, col))
          << "row " << row << " column " << sa.columns[col];
  // The restarted file says where it comes from.
  EXPECT_NE(r.meta().case_toml.find("restarted_from"), std::string::npos);
}

TEST(Restart, FromAMidRunCheckpointIsBitwiseTheUninterruptedRun) {
  // golden_impact: three phases, dynamic contacts, 80+ break events, end_time 2e-5 s.
  // Checkpoints at 1.1e-5 and 2.2e-5 s; the file holds the last, 0.73 of the way.
  expect_bitwise_restart("golden_impact", "1.1e-5");
}

TEST(Restart, RandomNetworkRestartsBitwise) {
  // golden_random2d: a random network (rebuilt from its seed on restart) with Weibull
  // strengths, dynamic contacts, 300+ break events, end_time 4e-5 s; checkpoint at 3e-5 s.
  expect_bitwise_restart("golden_random2d", "1.5e-5");
}

TEST(Restart, RandomNetwork3dRestartsBitwise) {
  // golden_random3d: a random3d cube (voro++ cells), Weibull strengths, dynamic contacts.
  expect_bitwise_restart("golden_random3d", "5e-6");
}

// A run whose bonds are given by targets (E, sigma_t): `run --restart` once exited 2 ("cannot
// redefine existing table 'bonds'") because the stored case was not TOML. Now the restart is
// bitwise, and the run file's stored case, written out as it is, is a case `run` accepts and
// that runs to the same end state.
TEST(Restart, TargetBondRunRestartsBitwiseAndItsStoredCaseRunsAsItIs) {
  std::filesystem::create_directories(kOut);
  std::ifstream in(kData + "/cases/small_pull.toml");
  std::string text(std::istreambuf_iterator<char>(in), {});
  const std::string law = "k = 8.66e7\nbreak = \"peak\"\n";
  text.replace(text.find(law), law.size(), "E = 5.0e10\nsigma_t = 1.0e7\n");
  const std::string end = "end_time = 2.0e-5";
  text.replace(text.find(end), end.size(), "end_time = 6.0e-6");
  const std::string c = kOut + "/targets.toml";
  std::ofstream(c) << text;
  for (const char* d : {"/ta", "/tb", "/tc"})
    std::filesystem::remove_all(kOut + d);
  ASSERT_EQ(pmfrag("run " + c + " --out " + kOut + "/ta --no-progress", "ta"), 0) << log_of("ta");
  ASSERT_EQ(
      pmfrag("run " + c + " --out " + kOut + "/tb --no-progress --checkpoint-every 4e-6", "tb"), 0)
      << log_of("tb");
  const std::string ck = kOut + "/tb/small_pull.checkpoint.h5";
  const std::uint64_t k = pm::read_checkpoint(ck).simulation.state.step;
  ASSERT_EQ(pmfrag("run --restart " + ck + " --no-progress", "tr"), 0) << log_of("tr");
  const pm::RunReader a(kOut + "/ta/small_pull.h5");
  const pm::RunReader r(kOut + "/tb/small_pull_from_step" + std::to_string(k) + ".h5");
  expect_same_frame(a.frame(a.frames().size() - 1), r.frame(r.frames().size() - 1));

  // The stored cases of the first run and of the restart, run as they are.
  for (const pm::RunReader* run : {&a, &r}) {
    const std::string stored = kOut + "/stored.toml";
    std::ofstream(stored) << run->meta().case_toml;
    std::filesystem::remove_all(kOut + "/tc");
    ASSERT_EQ(pmfrag("run " + stored + " --out " + kOut + "/tc --no-progress", "tc"), 0)
        << log_of("tc");
    const pm::RunReader s(kOut + "/tc/small_pull.h5");
    expect_same_frame(a.frame(a.frames().size() - 1), s.frame(s.frames().size() - 1));
  }
}

TEST(Restart, ForeignAndMissingCheckpointsAreRefusedWithExit4) {
  std::filesystem::create_directories(kOut);
  // A run file is HDF5 but not a checkpoint.
  ASSERT_EQ(pmfrag("run " + kData + "/cases/paraview_2d.toml --out " + kOut +
                       "/foreign --overwrite --no-progress",
                   "foreign_run"),
            0);
  EXPECT_EQ(pmfrag("run --restart " + kOut + "/foreign/paraview_2d.h5", "foreign"), 4);
  EXPECT_NE(log_of("foreign").find("not a pmfrag checkpoint"), std::string::npos)
      << log_of("foreign");
  std::ofstream(kOut + "/text.h5") << "not hdf5";
  EXPECT_EQ(pmfrag("run --restart " + kOut + "/text.h5", "text"), 4);
  EXPECT_EQ(pmfrag("run --restart " + kOut + "/none.h5", "none"), 4);
  EXPECT_EQ(pmfrag("run x.toml --restart y.h5", "both"), 1);
}

} // namespace
