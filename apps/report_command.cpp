#include "apps/report_command.hpp"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

#include "pm/errors.hpp"
#include "pm/output/run_reader.hpp"
#include "pm/run/option_values.hpp"

#ifndef PMFRAG_REPORT_DIR
#error "PMFRAG_REPORT_DIR (the folder holding pmfrag_report/) must be defined by the build"
#endif

namespace pmfrag_app {
namespace {

namespace fs = std::filesystem;

// The renderer folder: $PMFRAG_REPORT_DIR, else the source tree's report/ (compiled in).
std::string renderer_dir() {
  const char* env = std::getenv("PMFRAG_REPORT_DIR");
  const std::string dir = env && *env ? env : PMFRAG_REPORT_DIR;
  if (!fs::exists(fs::path(dir) / "pmfrag_report" / "__main__.py"))
    throw pm::OutputError("the report renderer is not at " + dir +
                          "/pmfrag_report (set PMFRAG_REPORT_DIR to the folder holding it)");
  return dir;
}

// Debian's interpreter, which has python3-matplotlib, h5py and numpy; $PMFRAG_PYTHON overrides.
std::string interpreter() {
  const char* env = std::getenv("PMFRAG_PYTHON");
  const std::string py = env && *env ? env : "/usr/bin/python3";
  if (access(py.c_str(), X_OK) != 0)
    throw pm::OutputError("cannot run " + py +
                          " for the report (apt-get install python3 "
                          "python3-matplotlib python3-h5py python3-numpy; scripts/setup.sh)");
  return py;
}

// The DIR or RUN.h5 argument (the first that is neither an option nor --out's value).
std::string directory_argument(const std::vector<std::string>& args) {
  std::string dir;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "--out") {
      pm::option_value(args, k);
    } else if (!a.empty() && a[0] == '-') {
      throw pm::UsageError("unknown option '" + a + "'");
    } else if (dir.empty()) {
      dir = a;
    } else {
      throw pm::UsageError("more than one directory or run file given ('" + dir + "' and '" + a +
                           "')");
    }
  }
  if (dir.empty())
    throw pm::UsageError("needs a directory (a workflow's output or a run's --out) or a run "
                         "file NAME.h5");
  return dir;
}

// A folder to report, or one run file (the renderer checks that it is a pmfrag run file).
void check_directory(const std::string& dir) {
  std::error_code ec;
  if (fs::is_regular_file(dir, ec) && fs::path(dir).extension() == ".h5")
    return;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw pm::OutputError(dir + ": neither a directory nor a run file NAME.h5 (written by pmfrag "
                                "run) to report");
  if (!fs::is_directory(dir, ec))
    throw pm::OutputError(dir + ": no such directory or run file");
  if (fs::exists(fs::path(dir) / "summary.json", ec))
    return;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".h5")
      return;
  throw pm::OutputError(dir + ": neither a summary.json (written by calibrate or validate) "
                              "nor a run file NAME.h5 (written by pmfrag run) to report");
}

// The run file given, or every run file of a plain run directory, is read whole before
// rendering, so a damaged one is refused (exit 4, naming the dataset) instead of half-drawn
// by the renderer. Checkpoints and other HDF5 files are left to the renderer.
void verify_run_files(const std::string& target) {
  const auto verify = [](const std::string& path) {
    if (pm::hdf5_format_tag(path) == "pmfrag-run")
      pm::verify_run_file(path);
  };
  std::error_code ec;
  if (fs::is_regular_file(target, ec)) { // report RUN.h5
    try {
      if (pm::hdf5_format_tag(target) != "pmfrag-run")
        return;
    } catch (const pm::OutputError&) {
      return; // not HDF5 at all: the renderer refuses it as "not a pmfrag run file" (exit 4)
    }
    pm::verify_run_file(target);
    return;
  }
  if (fs::exists(fs::path(target) / "summary.json", ec))
    return;
  for (const auto& e : fs::directory_iterator(target, ec))
    if (e.path().extension() == ".h5")
      verify(e.path().string());
}

} // namespace

int run_report_command(const std::vector<std::string>& args) {
  const std::string target = directory_argument(args);
  check_directory(target);
  verify_run_files(target);
  const std::string dir = renderer_dir();
  const std::string py = interpreter();
  std::vector<std::string> argv_s = {py, "-m", "pmfrag_report"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_s)
    argv.push_back(s.data());
  argv.push_back(nullptr);

  // The renderer runs `pmfrag fragments` for the run report's fragment section: this binary.
  std::error_code exe_ec;
  const std::string self = fs::read_symlink("/proc/self/exe", exe_ec).string();

  const pid_t pid = fork();
  if (pid < 0)
    throw pm::ResourceError(std::string("cannot start the report renderer: ") +
                            std::strerror(errno));
  if (pid == 0) {
    const char* old = std::getenv("PYTHONPATH");
    const std::string path = old && *old ? dir + ":" + old : dir;
    setenv("PYTHONPATH", path.c_str(), 1);
    setenv("PYTHONDONTWRITEBYTECODE", "1", 1); // no __pycache__ in the source tree
    setenv("MPLBACKEND", "Agg", 1);            // never a display
    if (!exe_ec && !self.empty())
      setenv("PMFRAG_EXE", self.c_str(), 0); // a PMFRAG_EXE given by the caller wins
    execv(py.c_str(), argv.data());
    const std::string msg = "pmfrag: cannot run " + py + ": " + std::strerror(errno) + "\n";
    [[maybe_unused]] const auto n = write(STDERR_FILENO, msg.data(), msg.size());
    std::_Exit(pm::kExitIo); // exec failed although access() said it could run
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR)
      throw pm::OutputError(std::string("waiting for the report renderer: ") +
                            std::strerror(errno));
  if (WIFEXITED(status))
    return WEXITSTATUS(status);
  if (WIFSIGNALED(status) && (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM))
    return pm::kExitStopped;
  throw std::runtime_error("the report renderer died of signal " +
                           std::to_string(WTERMSIG(status)));
}

} // namespace pmfrag_app
