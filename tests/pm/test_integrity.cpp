// Hostile input and damaged files (doc/robustness.md, "Checksums and hostile input"):
// checkpoints and run files with random bytes flipped or zeroed are refused (pm::OutputError
// naming the damaged dataset) or read back identical to the undamaged file; a second writer
// of the same output is refused; symlinks are replaced, never followed; FIFOs and
// directories are refused by every path reader; a signal while the model is built is a clean
// stop; an over-long run.name is a case error.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "pm/case/case_file.hpp"
#include "pm/errors.hpp"
#include "pm/output/checkpoint_file.hpp"
#include "pm/output/run_reader.hpp"
#include "pm/output/run_writer.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kCase = std::string(PMFRAG_SOURCE_DIR) + "/fuzz/seeds/tiny_impact.toml";
const fs::path kOut = fs::path(PMFRAG_TEST_OUT_DIR) / "integrity_tests";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_text(const fs::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary) << s;
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// Runs the binary with `args` (stdout and stderr to `log`), killing it after `timeout_s`.
// Returns the wait status; *log_text gets the output.
int spawn(const std::vector<std::string>& args, const fs::path& log, std::string* log_text,
          double timeout_s = 60, pid_t* started = nullptr, int signal_after_ms = -1,
          int signal = SIGTERM, bool from_reexec = false) {
  const pid_t pid = fork();
  if (pid == 0) {
    unsetenv("OMP_WAIT_POLICY"); // so that pmfrag re-executes itself (pm/run/threads.cpp)
    unsetenv("GOMP_SPINCOUNT");
    unsetenv("PMFRAG_WAIT_POLICY_APPLIED");
    if (!std::freopen(log.c_str(), "w", stderr) || dup2(fileno(stderr), STDOUT_FILENO) < 0)
      _exit(90);
    std::vector<char*> argv = {const_cast<char*>(PMFRAG_EXE)};
    for (const std::string& a : args)
      argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(PMFRAG_EXE, argv.data());
    _exit(91);
  }
  if (started)
    *started = pid;
  if (from_reexec) {
    const fs::path environ = fs::path("/proc") / std::to_string(pid) / "environ";
    const auto wait0 = std::chrono::steady_clock::now();
    while (!has(read_text(environ), "PMFRAG_WAIT_POLICY_APPLIED") &&
           std::chrono::steady_clock::now() - wait0 < std::chrono::seconds(30))
      std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  const auto t0 = std::chrono::steady_clock::now();
  bool signalled = false;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (signal_after_ms >= 0 && !signalled && ms >= signal_after_ms) {
      kill(pid, signal);
      signalled = true;
    }
    if (ms > timeout_s * 1000) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      ADD_FAILURE() << "pmfrag did not finish within " << timeout_s << " s: " << args[0];
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (log_text)
    *log_text = read_text(log);
  return status;
}

int exit_code(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1000 - WTERMSIG(status);
}

// Bytes of every field a reader returns, for "read back identical" (doubles bitwise).
struct Digest {
  std::string bytes;
  template <class T> void add(const std::vector<T>& v) {
    add(v.size());
    bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void add(const std::string& s) {
    add(s.size());
    bytes += s;
  }
  template <class T> void add(const T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes.append(reinterpret_cast<const char*>(&x), sizeof x);
  }
};

std::string digest(const pm::CheckpointData& c) {
  Digest d;
  for (const std::string* s : {&c.case_toml, &c.case_path, &c.build_info, &c.run_file})
    d.add(*s);
  d.add(c.next_frame);
  d.add(c.next_series_row);
  const pm::SimulationSnapshot& sn = c.simulation;
  const pm::State& s = sn.state;
  for (double x : {s.time, s.broken_energy, s.boundary_work, s.damped_energy, s.friction_energy})
    d.add(x);
  d.add(s.step);
  d.add(s.broken_bonds);
  d.add(s.particles.dim);
  for (int k = 0; k < 3; ++k) {
    d.add(s.particles.x[k]);
    d.add(s.particles.v[k]);
    d.add(s.particles.f[k]);
  }
  d.add(s.particles.phase);
  d.add(s.particles.motion);
  d.add(s.slots.stride);
  d.add(s.slots.neighbour);
  d.add(s.slots.bond_class);
  d.add(s.slots.initial_count);
  d.add(s.slots.break2);
  d.add(s.slots.rest_scale);
  d.add(s.slots.stiffness_scale);
  d.add(sn.mass_scale);
  d.add(sn.initial_energy);
  d.add(sn.constrained_force_before);
  d.add(sn.over_break);
  d.add(sn.damping_force);
  const pm::ContactsState& k = sn.contacts;
  d.add(k.list.candidate_start);
  d.add(k.list.candidate);
  d.add(k.list.pair_i);
  d.add(k.list.pair_j);
  d.add(k.list.pair_slot);
  for (int a = 0; a < 3; ++a) {
    d.add(k.list.reference[a]);
    d.add(k.shear[a]);
  }
  d.add(k.list.cell_origin);
  d.add(k.active);
  d.add(k.list.rebuilds);
  d.add(k.list.full_rebuilds);
  d.add(k.list.movers);
  return d.bytes;
}

// Everything RunReader returns (what `fragments` and the report are made from).
std::string digest_run_file(const std::string& path) {
  const pm::RunReader r(path);
  Digest d;
  const pm::RunMetaStrings m = r.meta();
  for (const std::string* s :
       {&m.case_toml, &m.case_path, &m.build_info, &m.pmfrag_version, &m.created})
    d.add(*s);
  const pm::LatticeRecord L = r.lattice();
  for (double x : {L.r0, L.thickness, L.dt, L.time})
    d.add(x);
  d.add(L.step);
  for (const auto& c : L.positions)
    d.add(c);
  d.add(L.phase);
  d.add(L.motion_class);
  d.add(L.initial_bond_count);
  for (const std::string& s : L.phase_names)
    d.add(s);
  d.add(L.motion_class_mass);
  d.add(L.motion_class_constrained_mask);
  d.add(L.motion_class_phase);
  d.add(L.mass_scale);
  for (const pm::BondRecord& b : L.bonds) {
    d.add(b.i);
    d.add(b.j);
    d.add(b.bond_class);
  }
  for (const pm::BondClass& c : L.bond_classes) {
    d.add(c.type_name);
    d.add(c.shell);
    d.add(c.law.p);
    d.add(c.law.q);
    for (double x : {c.law.G, c.law.H, c.rest_length, c.break_length})
      d.add(x);
  }
  for (const pm::Group& g : L.groups) {
    d.add(g.name);
    d.add(g.particles);
  }
  d.add(r.frames().size());
  for (std::size_t k = 0; k < r.frames().size(); ++k) {
    const pm::FrameRecord f = r.frame(k);
    d.add(f.time);
    d.add(f.step);
    for (int a = 0; a < 3; ++a) {
      d.add(f.positions[a]);
      d.add(f.velocities[a]);
      d.add(f.forces[a]);
    }
    d.add(f.damage);
    d.add(f.intact_bonds);
    d.add(f.fragment);
  }
  for (const pm::BreakEvent& e : r.break_events()) {
    d.add(e.time);
    d.add(e.step);
    d.add(e.i);
    d.add(e.j);
    d.add(e.slot);
    d.add(e.bond_class);
    for (int a = 0; a < 3; ++a)
      d.add(e.midpoint[a]);
    d.add(e.stretch);
    d.add(e.energy);
  }
  const pm::SeriesRecord s = r.series();
  for (const std::string& c : s.columns)
    d.add(c);
  d.add(s.values);
  return d.bytes;
}

// 20 random bytes of `clean`, each XORed with a random non-zero byte (odd trials) or set to
// zero (even trials), skipping the first 8 bytes (the HDF5 signature: a file without it is
// "not an HDF5 file", which tests nothing).
std::string damaged(const std::string& clean, int trial, std::mt19937_64& rng) {
  std::string bytes = clean;
  std::uniform_int_distribution<std::size_t> where(8, bytes.size() - 1);
  std::uniform_int_distribution<int> value(1, 255);
  for (int k = 0; k < 20; ++k) {
    const std::size_t at = where(rng);
    bytes[at] = trial % 2 ? char(std::uint8_t(bytes[at]) ^ std::uint8_t(value(rng))) : '\0';
  }
  return bytes;
}

int trials() {
  const char* env = std::getenv("PMFRAG_CORRUPTION_TRIALS");
  return env && *env ? std::max(1, std::atoi(env)) : 40;
}

struct Tally {
  int refused = 0, identical = 0, silent = 0, named_dataset = 0;
};

// Builds the run file and a mid-run checkpoint of tiny_impact once.
const fs::path& clean_files() {
  static const fs::path dir = [] {
    // One folder per test process: ctest runs the two damage trials at once, and a shared
    // folder would have the second run refused by the first's lock.
    const fs::path d = kOut / ("clean_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    std::string log;
    const int status = spawn({"run", kCase, "--out", d.string(), "--threads", "1", "--no-progress",
                              "--checkpoint-every", "3e-6"},
                             d / "log.txt", &log);
    EXPECT_EQ(exit_code(status), 0) << log;
    return d;
  }();
  return dir;
}

TEST(Integrity, DamagedCheckpointsAreRefusedOrReadIdentical) {
  const fs::path clean = clean_files() / "tiny_impact.checkpoint.h5";
  ASSERT_TRUE(fs::exists(clean));
  const std::string original = digest(pm::read_checkpoint(clean.string()));
  const std::string bytes = read_text(clean);
  const fs::path path = kOut / "damaged.checkpoint.h5";
  std::mt19937_64 rng(20261222);
  Tally t;
  const int n = trials();
  for (int trial = 0; trial < n; ++trial) {
    write_text(path, damaged(bytes, trial, rng));
    try {
      const std::string got = digest(pm::read_checkpoint(path.string()));
      (got == original ? t.identical : t.silent)++;
      EXPECT_EQ(got, original) << "trial " << trial << ": a damaged checkpoint read differently";
    } catch (const pm::OutputError& e) {
      ++t.refused;
      EXPECT_TRUE(has(e.what(), path.string())) << e.what();
      if (has(e.what(), "dataset /") || has(e.what(), "damaged"))
        ++t.named_dataset;
    }
  }
  std::printf("checkpoints: %d trials, %d refused (%d naming the damaged dataset), %d read "
              "identical (damage in unused bytes), %d silently different\n",
              n, t.refused, t.named_dataset, t.identical, t.silent);
  EXPECT_EQ(t.silent, 0);
}

TEST(Integrity, DamagedRunFilesAreRefusedOrReadIdentical) {
  const fs::path clean = clean_files() / "tiny_impact.h5";
  const std::string original = digest_run_file(clean.string());
  const std::string bytes = read_text(clean);
  const fs::path path = kOut / "damaged_run.h5";
  std::mt19937_64 rng(7);
  Tally t;
  const int n = trials();
  for (int trial = 0; trial < n; ++trial) {
    write_text(path, damaged(bytes, trial, rng));
    try {
      pm::verify_run_file(path.string());
      const std::string got = digest_run_file(path.string());
      (got == original ? t.identical : t.silent)++;
      EXPECT_EQ(got, original) << "trial " << trial << ": a damaged run file read differently";
    } catch (const pm::OutputError& e) {
      ++t.refused;
      EXPECT_TRUE(has(e.what(), path.string())) << e.what();
      if (has(e.what(), "dataset /") || has(e.what(), "damaged"))
        ++t.named_dataset;
    }
  }
  std::printf("run files: %d trials, %d refused (%d naming the damaged dataset), %d read "
              "identical, %d silently different\n",
              n, t.refused, t.named_dataset, t.identical, t.silent);
  EXPECT_EQ(t.silent, 0);
}

// Raw data and stored strings carry checksums: a changed number or a changed case text is
// named (before: read as wrong data, since only HDF5's metadata was checksummed).
TEST(Integrity, ChangedDataAndCaseTextAreNamed) {
  const std::string bytes = read_text(clean_files() / "tiny_impact.checkpoint.h5");
  const std::size_t at = bytes.find("[run]"); // inside /meta/case_toml
  ASSERT_NE(at, std::string::npos);
  std::string edited = bytes;
  edited[at + 1] = 'R';
  const fs::path path = kOut / "edited_case.checkpoint.h5";
  write_text(path, edited);
  try {
    (void)pm::read_checkpoint(path.string());
    ADD_FAILURE() << "an edited case text was read";
  } catch (const pm::OutputError& e) {
    EXPECT_TRUE(has(e.what(), "/meta/case_toml")) << e.what();
    EXPECT_TRUE(has(e.what(), "damaged")) << e.what();
  }
}

TEST(Integrity, ASecondWriterOfTheSameOutputIsRefused) {
  const fs::path dir = kOut / "lock";
  fs::remove_all(dir);
  fs::create_directories(dir);
  pm::Simulation sim = pmtest::make_sim(pmtest::hex_spec(0.02, 0.01));
  pm::RunMetadata meta;
  meta.case_path = "first.toml";
  meta.overwrite = true;
  const std::string path = (dir / "run.h5").string();
  {
    pm::RunWriter first(path, sim, meta);
    first.write_frame(sim);
    EXPECT_TRUE(fs::exists(path + ".lock"));
    try {
      pm::RunWriter second(path, sim, meta);
      ADD_FAILURE() << "a second writer of the same run file was admitted";
    } catch (const pm::OutputError& e) {
      EXPECT_TRUE(has(e.what(), "another run is writing")) << e.what();
      EXPECT_TRUE(has(e.what(), "first.toml")) << e.what(); // names the other run
    }
    first.write_frame(sim); // the first is unharmed
    first.close();
  }
  EXPECT_FALSE(fs::exists(path + ".lock"));
  EXPECT_EQ(pm::RunReader(path).frames().size(), 2u);
  pm::RunWriter again(path, sim, meta); // the lock went with the first writer
}

// Two `run --overwrite` into one folder at once: each exits 0 or 4 (refused, naming the other
// run), never anything else, and the file left behind reads whole.
TEST(Integrity, TwoOverwritingRunsLeaveAReadableFile) {
  std::string text = read_text(kCase);
  const std::string from = "end_time = 4.0e-6";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "end_time = 2.0e-4"); // ~4000 steps, 200 frames
  const fs::path dir = kOut / "overwrite";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string case_path = (dir / "long.toml").string();
  write_text(case_path, text);
  int refused = 0;
  for (int attempt = 0; attempt < 10; ++attempt) {
    std::vector<pid_t> pids(2);
    for (int k = 0; k < 2; ++k) {
      pids[std::size_t(k)] = fork();
      if (pids[std::size_t(k)] == 0) {
        const std::string log = (dir / ("log" + std::to_string(k) + ".txt")).string();
        if (!std::freopen(log.c_str(), "w", stderr))
          _exit(90);
        execl(PMFRAG_EXE, PMFRAG_EXE, "run", case_path.c_str(), "--out", dir.c_str(), "--overwrite",
              "--threads", "1", "--no-progress", static_cast<char*>(nullptr));
        _exit(91);
      }
    }
    int ok = 0;
    for (int k = 0; k < 2; ++k) {
      int status = 0;
      waitpid(pids[std::size_t(k)], &status, 0);
      const int code = exit_code(status);
      const std::string log = read_text(dir / ("log" + std::to_string(k) + ".txt"));
      EXPECT_TRUE(code == 0 || code == 4) << "exit " << code << ": " << log;
      if (code == 0)
        ++ok;
      if (code == 4) {
        ++refused;
        EXPECT_TRUE(has(log, "another run is writing")) << log;
      }
    }
    EXPECT_GE(ok, 1);
    EXPECT_NO_THROW(pm::verify_run_file((dir / "tiny_impact.h5").string()))
        << "attempt " << attempt;
  }
  std::printf("two overwriting runs, 10 attempts: %d runs refused by the lock\n", refused);
}

TEST(Integrity, OverwriteReplacesASymlinkAndNeverWritesThroughIt) {
  const fs::path dir = kOut / "symlink";
  const fs::path outside = kOut / "outside";
  fs::remove_all(dir);
  fs::remove_all(outside);
  fs::create_directories(dir);
  fs::create_directories(outside);
  const std::vector<std::string> names = {"tiny_impact.h5", "tiny_impact.xmf",
                                          "tiny_impact_series.csv", "tiny_impact.xmf.tmp",
                                          "tiny_impact.checkpoint.h5.tmp"};
  for (const std::string& name : names) {
    write_text(outside / name, "precious");
    fs::create_symlink(outside / name, dir / name);
  }
  std::string log;
  // Without --overwrite the existing (linked) run file is refused, and nothing is touched.
  EXPECT_EQ(exit_code(spawn({"run", kCase, "--out", dir.string(), "--no-progress"},
                            kOut / "symlink.log", &log)),
            4)
      << log;
  EXPECT_EQ(exit_code(spawn({"run", kCase, "--out", dir.string(), "--no-progress", "--overwrite",
                             "--checkpoint-every", "2e-6"},
                            kOut / "symlink.log", &log)),
            0)
      << log;
  for (const std::string& name : names)
    EXPECT_EQ(read_text(outside / name), "precious") << name << " was written through";
  for (const std::string& name : {"tiny_impact.h5", "tiny_impact.xmf", "tiny_impact_series.csv"})
    EXPECT_FALSE(fs::is_symlink(dir / name)) << name;
  EXPECT_NO_THROW(pm::verify_run_file((dir / "tiny_impact.h5").string()));
}

TEST(Integrity, EveryPathReaderRefusesFifosAndDirectories) {
  const fs::path dir = kOut / "fifo";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string fifo = (dir / "pipe.toml").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string folder = (dir / "folder.h5").string();
  fs::create_directories(folder);
  for (const std::string& path : {fifo, folder}) {
    EXPECT_THROW((void)pm::read_case_file(path), pm::OutputError);
    EXPECT_THROW((void)pm::read_checkpoint(path), pm::OutputError);
    EXPECT_THROW((void)pm::RunReader(path), pm::OutputError);
    const std::vector<std::vector<std::string>> commands = {
        {"check", path},
        {"run", path, "--out", (dir / "out").string()},
        {"run", "--restart", path, "--out", (dir / "out").string()},
        {"fragments", path},
        {"bridge", "forward", path}};
    for (const auto& args : commands) {
      std::string log;
      const int code = exit_code(spawn(args, dir / "log.txt", &log, 20));
      EXPECT_EQ(code, 4) << args[0] << " " << path << ": " << log;
      // (fragments names a folder in its own words first)
      EXPECT_TRUE(has(log, "must be a regular file") || has(log, "is a directory")) << log;
    }
  }
  try {
    (void)pm::read_case_file(fifo);
  } catch (const pm::OutputError& e) {
    EXPECT_TRUE(has(e.what(), "FIFO")) << e.what();
  }
}

// SIGTERM or SIGINT at any moment of a run from pmfrag's first instruction on (the clock
// starts when the process has re-executed itself for the wait policy, which shows in its
// environment): exit 7 (stopped) or 0 (finished), never death by the signal. Before that
// only the dynamic loader has run (doc/robustness.md).
TEST(Integrity, ASignalWhileTheModelIsBuiltIsACleanStop) {
  const std::string soak = std::string(PMFRAG_TEST_DATA_DIR) + "/cases/soak_impact.toml";
  const fs::path dir = kOut / "signal";
  int stopped = 0;
  for (const int delay : {0, 20, 60, 120, 250, 400, 600, 900}) {
    for (const int sig : {SIGTERM, SIGINT}) {
      fs::remove_all(dir);
      std::string log;
      const int status = spawn({"run", soak, "--out", dir.string(), "--no-progress"},
                               kOut / "signal.log", &log, 60, nullptr, delay, sig, true);
      const int code = exit_code(status);
      EXPECT_TRUE(code == 7 || code == 0)
          << "signal " << sig << " at " << delay << " ms: exit " << code << "\n"
          << log;
      if (code == 7) {
        ++stopped;
        EXPECT_TRUE(has(log, "stopped on request")) << log;
      }
    }
  }
  EXPECT_GT(stopped, 0);
}

TEST(Integrity, AnOverLongRunNameIsACaseErrorAtItsKey) {
  std::string text = read_text(kCase);
  const std::string from = "name = \"tiny_impact\"";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "name = \"" + std::string(300, 'n') + "\"");
  fs::create_directories(kOut);
  const std::string path = (kOut / "long_name.toml").string();
  write_text(path, text);
  for (const std::string& command : {"check", "run"}) {
    std::string log;
    const int code = exit_code(spawn({command, path, "--out", (kOut / "long_name").string()},
                                     kOut / "long_name.log", &log));
    EXPECT_EQ(code, 2) << command << ": " << log;
    EXPECT_TRUE(has(log, path + ":5:")) << log; // run.name's line
    EXPECT_TRUE(has(log, "at most 200 bytes")) << log;
    EXPECT_TRUE(has(log, "this one has 300")) << log;
  }
}

} // namespace
