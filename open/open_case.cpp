#include "open_case.hpp"

#include <filesystem>
#include <utility>

#include "bridge/case_targets.hpp"

namespace pm {

CaseFile open_case_file(const std::string& path) {
  CaseFile cf = read_case_file(path);
  bridge::resolve_bond_targets(cf);
  return cf;
}

CaseFile open_case_text(const std::string& text, const std::string& path) {
  CaseFile cf = read_case_text(text, path);
  bridge::resolve_bond_targets(cf);
  return cf;
}

CaseFile open_case_table(toml::table root, const std::string& path) {
  CaseFile cf = read_case_table(std::move(root), path);
  bridge::resolve_bond_targets(cf);
  return cf;
}

RunPlan open_plan_file(const std::string& path) {
  return make_run_plan(open_case_file(path));
}

RunPlan open_plan_text(const std::string& text, const std::string& path) {
  return make_run_plan(open_case_text(text, path));
}

OpenedCheckpoint open_checkpoint(const std::string& path) {
  OpenedCheckpoint c;
  c.path = path;
  c.data = read_checkpoint(path);
  // The stored case keeps the targets as given; they resolve to the same bonds again.
  c.case_file = open_case_text(c.data.case_toml, c.data.case_path);
  return c;
}

ResumedPlan resume_plan(OpenedCheckpoint c) {
  ResumedPlan r{make_run_plan(c.case_file), {}};
  ResumePoint& at = r.at;
  at.step = c.data.simulation.state.step;
  at.time = c.data.simulation.state.time;
  r.plan.simulation->restore(std::move(c.data.simulation));
  at.checkpoint_path = std::move(c.path);
  at.run_file = std::move(c.data.run_file);
  at.run_file_stem = r.plan.source.name + "_from_step" + std::to_string(at.step);
  at.next_frame = c.data.next_frame;
  at.next_series_row = c.data.next_series_row;
  return r;
}

ResumedPlan resume_plan(const std::string& checkpoint_path) {
  return resume_plan(open_checkpoint(checkpoint_path));
}

void set_resume_options(const ResumePoint& at, RunOptions& o) {
  o.resume = true;
  o.resume_next_frame = at.next_frame;
  o.resume_next_series_row = at.next_series_row;
  o.restarted_from = at.checkpoint_path;
  o.run_file_stem = at.run_file_stem;
  if (o.out_dir.empty()) {
    const std::filesystem::path dir = std::filesystem::path(at.checkpoint_path).parent_path();
    o.out_dir = (dir.empty() ? std::filesystem::path(".") : dir).string();
  }
}

} // namespace pm
