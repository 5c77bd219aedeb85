// The one way into a case. Every program starts a run here: the command line, the Python
// module, the FEM, the validation commands, the fuzz targets and the bench. A case is read and
// checked (pm_case), its bond types given by targets (E, sigma_t) are calibrated by the bridge
// (bridge_case), and the plan is built (pm_run); or a plan is resumed from a checkpoint.
#pragma once

#include <cstdint>
#include <string>

#include <toml++/toml.h>

#include "pm/case/case_file.hpp"
#include "pm/output/checkpoint_file.hpp"
#include "pm/run/run_plan.hpp"
#include "pm/run/runner.hpp"

namespace pm {

// A case read, checked and with its bond targets resolved: ready for make_run_plan (or for
// the FEM, which needs the case but not the particle model). Throws CaseError (file:line).
CaseFile open_case_file(const std::string& path);
// TOML text; path names it in messages and resolves relative CSV paths.
CaseFile open_case_text(const std::string& text, const std::string& path);
// A parsed table (built or overridden in code, e.g. the Python module's dicts).
CaseFile open_case_table(toml::table root, const std::string& path);

// open_case_file + make_run_plan: a runnable plan at t = 0.
RunPlan open_plan_file(const std::string& path);
RunPlan open_plan_text(const std::string& text, const std::string& path);

// A checkpoint read (OutputError if it is not one) with its stored case opened.
struct OpenedCheckpoint {
  std::string path;
  CheckpointData data;
  CaseFile case_file; // the checkpoint's case, bond targets resolved
};
OpenedCheckpoint open_checkpoint(const std::string& path);

// Where a checkpoint left a run: what run() needs to continue its output.
struct ResumePoint {
  std::string checkpoint_path;       // resumed from
  std::string run_file;              // the run file the checkpointed run was writing
  std::string run_file_stem;         // of the linked run file: NAME_from_stepK
  std::uint64_t step = 0;            // K
  double time = 0;                   // [s]
  std::uint64_t next_frame = 0;      // the output schedule's position
  std::uint64_t next_series_row = 0; //
};

// A plan put back where a checkpoint left it: its case rebuilt, its state restored.
struct ResumedPlan {
  RunPlan plan;
  ResumePoint at;
};
// Throws OutputError for an unreadable checkpoint, CaseError for its case, ModelError for a
// state that does not fit the rebuilt model.
ResumedPlan resume_plan(const std::string& checkpoint_path);
ResumedPlan resume_plan(OpenedCheckpoint checkpoint);

// Sets what run() needs to continue from a resume point: the schedule's position, the linked
// run file's stem and restarted_from. An empty out_dir becomes the checkpoint's folder.
void set_resume_options(const ResumePoint& at, RunOptions& options);

} // namespace pm
