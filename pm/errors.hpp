// The one error model of pmfrag: every failure a user can cause or meet is one of these
// types, each with its process exit code. The command line catches pm::Error once (apps/);
// library users (tests, the Python module) catch the type they care about.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace pm {

// Exit codes scripts can rely on; the same table for every subcommand (README, --help).
enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 1,        // bad command line
  kExitCase = 2,         // bad case file or a model that cannot be built from it
  kExitUnstable = 3,     // the run went unstable; the last state was written
  kExitIo = 4,           // a file could not be read or written
  kExitResources = 5,    // not enough memory for what the case asks
  kExitInternal = 6,     // a defect in pmfrag (please report it)
  kExitStopped = 7,      // stopped by SIGINT/SIGTERM; the last state was written
  kExitChecksFailed = 8, // calibrate / validate ran and wrote everything, but a check is
                         // outside its tolerance (listed in the output and summary.json)
};

class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
  virtual int exit_code() const = 0;
  virtual const char* kind() const = 0; // short label printed before the message
};

// The command line is wrong (unknown option, missing value).
class UsageError : public Error {
public:
  using Error::Error;
  int exit_code() const override { return kExitUsage; }
  const char* kind() const override { return "usage error"; }
};

// A case file is wrong: "file:line:column: [table] key: what was expected".
class CaseError : public Error {
public:
  using Error::Error;
  int exit_code() const override { return kExitCase; }
  const char* kind() const override { return "case error"; }
};

// The case reads fine but describes a model that cannot be built or run (no bonds, a phase
// pair with no bond type, dt above the stable bound, ...). The message names the item.
// subject names the case item responsible ("group.top", "bond.ore-ore", "time_step.dt",
// "probe.F1"), so the case layer can point at its file:line; empty if no single item is.
class ModelError : public Error {
public:
  explicit ModelError(const std::string& message, std::string subject = {})
      : Error(message), subject_(std::move(subject)) {}
  int exit_code() const override { return kExitCase; }
  const char* kind() const override { return "model error"; }
  const std::string& subject() const { return subject_; }

private:
  std::string subject_;
};

// The integration failed (non-finite state, runaway speed, energy blow-up).
class InstabilityError : public Error {
public:
  using Error::Error;
  int exit_code() const override { return kExitUnstable; }
  const char* kind() const override { return "run unstable"; }
};

// The run was asked to stop (SIGINT, SIGTERM) and did so cleanly: last state written.
class StoppedError : public Error {
public:
  using Error::Error;
  int exit_code() const override { return kExitStopped; }
  const char* kind() const override { return "stopped"; }
};

// A file could not be read or written (output directory, HDF5, CSV tables).
class OutputError : public Error {
public:
  using Error::Error;
  int exit_code() const override { return kExitIo; }
  const char* kind() const override { return "output error"; }
};

// The case asks for more memory than the machine has (or than --max-memory allows).
class ResourceError : public Error {
public:
  using Error::Error;
  int exit_code() const override { return kExitResources; }
  const char* kind() const override { return "resource error"; }
};

} // namespace pm
