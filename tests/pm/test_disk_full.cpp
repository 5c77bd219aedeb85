// A full disk, simulated without root: the real binary runs as a child with RLIMIT_FSIZE set
// (SIGXFSZ ignored, so writes past the limit fail with EFBIG, as on a full disk they fail
// with ENOSPC). At every limit the run must end with the output error (exit 4) or finish
// (exit 0), never with a signal, and leave a run file that opens with every listed frame,
// break event and series row readable: the file as of its last complete flush.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "pm/output/run_reader.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kCase = std::string(PMFRAG_SOURCE_DIR) + "/fuzz/seeds/tiny_impact.toml";
const fs::path kOut = fs::path(PMFRAG_TEST_OUT_DIR) / "disk_full_tests";

// Runs `pmfrag run kCase --out dir` with the file size limit; returns the wait status.
int run_with_file_limit(const fs::path& dir, rlim_t bytes) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string log = (dir / "log.txt").string();
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN); // ignored dispositions survive exec
    const rlimit limit{bytes, bytes};
    setrlimit(RLIMIT_FSIZE, &limit);
    if (!std::freopen(log.c_str(), "w", stderr))
      _exit(90);
    const std::string out = dir.string();
    execl(PMFRAG_EXE, PMFRAG_EXE, "run", kCase.c_str(), "--out", out.c_str(), "--threads", "1",
          "--no-progress", static_cast<char*>(nullptr));
    _exit(91);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1))
    ++n;
  return n;
}

TEST(DiskFull, EveryLimitEndsWithTheOutputErrorAndAReadableFile) {
  // The uninterrupted run: 5 frames, 25 break events, 21 series rows, about 170 kB.
  const fs::path full = kOut / "unlimited";
  const int status = run_with_file_limit(full, RLIM_INFINITY);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_text(full / "log.txt");
  const pm::RunReader whole((full / "tiny_impact.h5").string());
  const std::size_t n = whole.particle_count();
  const std::size_t all_frames = whole.frames().size();
  const std::size_t all_events = whole.break_events().size();
  ASSERT_GE(all_frames, 4u);
  ASSERT_GT(all_events, 0u);
  int failed_with_frames = 0;
  for (rlim_t kb = 24; kb <= 200; kb += 16) {
    SCOPED_TRACE("file size limit " + std::to_string(kb) + " kB");
    const fs::path dir = kOut / ("limit_" + std::to_string(kb));
    const int st = run_with_file_limit(dir, kb * 1024);
    const std::string log = read_text(dir / "log.txt");
    ASSERT_TRUE(WIFEXITED(st)) << "killed by signal " << WTERMSIG(st) << "\n" << log;
    const int code = WEXITSTATUS(st);
    ASSERT_TRUE(code == 4 || code == 0) << log;
    const fs::path h5 = dir / "tiny_impact.h5";
    if (code == 4)
      EXPECT_NE(log.find("output error"), std::string::npos) << log;
    if (!fs::exists(h5)) {
      EXPECT_EQ(code, 4) << "no run file, yet success";
      continue; // the limit is below what creating the file needs: it is removed
    }
    const pm::RunReader r(h5.string());
    EXPECT_FALSE(r.dropped_incomplete_frame());
    EXPECT_LE(r.frames().size(), all_frames);
    for (std::size_t k = 0; k < r.frames().size(); ++k) {
      const pm::FrameRecord f = r.frame(k);
      EXPECT_EQ(f.positions[0].size(), n);
      EXPECT_EQ(f.damage.size(), n);
      // Bitwise the frame of the uninterrupted run: nothing half-written.
      EXPECT_EQ(f.positions[1], whole.frame(k).positions[1]);
    }
    const auto events = r.break_events();
    EXPECT_LE(events.size(), all_events);
    const pm::SeriesRecord s = r.series();
    if (s.rows > 0)
      EXPECT_EQ(s.columns.size(), whole.series().columns.size());
    // The sidecar never lists a frame the file does not hold.
    EXPECT_LE(count(read_text(dir / "tiny_impact.xmf"), "<Time "), r.frames().size());
    if (code == 4 && !r.frames().empty())
      ++failed_with_frames;
  }
  EXPECT_GE(failed_with_frames, 3) << "the limits must cut runs that had written frames";
}

} // namespace
