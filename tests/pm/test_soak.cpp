// Soak: a fracturing run of ~20 500 steps, stopped by SIGTERM at random moments (each stop
// writes a checkpoint), restarted from that checkpoint, with periodic checkpoints written in
// between, until it finishes. The chain must be the uninterrupted run: the break events of
// the segments, concatenated, are exactly its events (none lost, none repeated), the energy
// ledger's last series row and the final frame are bitwise its own, and the ledger's broken
// bond count equals the events and the bonds missing from the final frame.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "pm/output/run_reader.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kCase = std::string(PMFRAG_TEST_DATA_DIR) + "/cases/soak_impact.toml";
const fs::path kOut = fs::path(PMFRAG_TEST_OUT_DIR) / "soak_tests";

// The run file of a segment's folder (the one .h5 that is not a checkpoint), or "".
std::string run_file_in(const fs::path& dir) {
  if (!fs::exists(dir))
    return {};
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".h5" && name.find("checkpoint") == std::string::npos)
      return e.path().string();
  }
  return {};
}

// Starts pmfrag with args; if stop_after_ms >= 0, sends SIGTERM that long after the run file
// appears (the stop handlers are installed by then). Returns the exit code, -signal if killed.
int run_segment(const std::vector<std::string>& args, const fs::path& dir, int stop_after_ms) {
  fs::create_directories(dir);
  const std::string log = (dir / "log.txt").string();
  const pid_t pid = fork();
  if (pid == 0) {
    if (!std::freopen(log.c_str(), "w", stderr))
      _exit(90);
    std::vector<char*> argv{const_cast<char*>(PMFRAG_EXE)};
    for (const std::string& a : args)
      argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(PMFRAG_EXE, argv.data());
    _exit(91);
  }
  int status = 0;
  if (stop_after_ms >= 0) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (run_file_in(dir).empty() && std::chrono::steady_clock::now() < deadline &&
           waitpid(pid, &status, WNOHANG) == 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(stop_after_ms));
    kill(pid, SIGTERM); // harmless if it already finished (a zombie until waited for)
  }
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(Soak, StopRestartChainIsBitwiseTheUninterruptedRun) {
  fs::remove_all(kOut);
  const fs::path whole_dir = kOut / "whole";
  ASSERT_EQ(
      run_segment({"run", kCase, "--out", whole_dir.string(), "--threads", "1", "--no-progress"},
                  whole_dir, -1),
      0)
      << read_text(whole_dir / "log.txt");
  const pm::RunReader whole(run_file_in(whole_dir));
  const auto whole_events = whole.break_events();
  const pm::FrameRecord whole_last = whole.frame(whole.frames().size() - 1);
  ASSERT_GT(whole_last.step, 20000u);
  ASSERT_GT(whole_events.size(), 300u);

  std::mt19937 random(12122026);
  std::vector<pm::BreakEvent> chain_events;
  std::string checkpoint, previous_run_file;
  int stops = 0, segments = 0;
  for (; segments < 12; ++segments) {
    const fs::path dir = kOut / ("segment" + std::to_string(segments));
    std::vector<std::string> args = {"run"};
    if (checkpoint.empty())
      args.push_back(kCase);
    else
      args.insert(args.end(), {"--restart", checkpoint});
    // Threads alternate 1, 2: the continuation is bitwise on any thread count.
    args.insert(args.end(), {"--out", dir.string(), "--threads", segments % 2 ? "2" : "1",
                             "--no-progress", "--checkpoint-every", "1.5e-4"});
    const int stop_ms = segments < 5 ? int(20 + random() % 150) : -1;
    const int code = run_segment(args, dir, stop_ms);
    ASSERT_TRUE(code == 0 || code == 7) << "segment " << segments << " exit " << code << "\n"
                                        << read_text(dir / "log.txt");
    const pm::RunReader seg(run_file_in(dir));
    const auto events = seg.break_events();
    chain_events.insert(chain_events.end(), events.begin(), events.end());
    if (code == 0) {
      // A stop that lands on the last step leaves its checkpoint at the end: the restart then
      // has no step to take and writes no frame; the final frame is the stopped segment's.
      const pm::RunReader final_file(seg.frames().empty() ? previous_run_file : run_file_in(dir));
      ASSERT_FALSE(final_file.frames().empty()) << "segment " << segments;
      const pm::FrameRecord last = final_file.frame(final_file.frames().size() - 1);
      EXPECT_EQ(last.step, whole_last.step);
      for (int d = 0; d < 2; ++d) {
        EXPECT_EQ(last.positions[d], whole_last.positions[d]);
        EXPECT_EQ(last.velocities[d], whole_last.velocities[d]);
      }
      EXPECT_EQ(last.intact_bonds, whole_last.intact_bonds);
      const pm::SeriesRecord s = final_file.series(), w = whole.series();
      ASSERT_GT(s.rows, 0u);
      for (std::size_t c = 0; c < w.columns.size(); ++c)
        EXPECT_EQ(s.at(s.rows - 1, c), w.at(w.rows - 1, c)) << "ledger column " << w.columns[c];
      break;
    }
    ++stops;
    previous_run_file = run_file_in(dir);
    checkpoint = (dir / "soak_impact.checkpoint.h5").string();
    ASSERT_TRUE(fs::exists(checkpoint)) << read_text(dir / "log.txt");
  }
  std::printf("soak: %zu steps, %d stops by SIGTERM, %d restarts, %zu break events\n",
              std::size_t(whole_last.step), stops, segments, whole_events.size());
  EXPECT_GE(stops, 2) << "the stops must land inside the run";
  ASSERT_EQ(chain_events.size(), whole_events.size()) << "break events lost or repeated";
  for (std::size_t e = 0; e < whole_events.size(); ++e) {
    const pm::BreakEvent &a = chain_events[e], &b = whole_events[e];
    ASSERT_TRUE(a.step == b.step && a.i == b.i && a.j == b.j && a.time == b.time &&
                a.energy == b.energy)
        << "event " << e << ": step " << a.step << " (" << a.i << ", " << a.j << ") against step "
        << b.step << " (" << b.i << ", " << b.j << ")";
  }
  // The ledger: every event is one bond gone from the final frame's intact list.
  EXPECT_EQ(whole.lattice().bonds.size() - whole_last.intact_bonds.size(), whole_events.size());
}

} // namespace
