// Fuzz target: a mutated checkpoint file -> read_checkpoint -> the restart path of
// `pmfrag run --restart` (its case rebuilt, the state put back, a few steps). HDF5 on garbage
// must give a pm::OutputError, a state that does not fit the model a pm::ModelError; never a
// crash, a hang or an unbounded allocation.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "bridge/case_targets.hpp"
#include "fuzz_support.hpp"
#include "pm/errors.hpp"
#include "pm/output/checkpoint_file.hpp"
#include "pm/run/run_plan.hpp"

namespace {
constexpr double kMaxSites = 4000;
constexpr int kSteps = 3;
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 20))
    return -1;
  const std::string path = fuzz::write_scratch("checkpoint.h5", data, size);
  try {
    pm::CheckpointData ck = pm::read_checkpoint(path);
    pm::CaseFile cf = pm::read_case_text(ck.case_toml, ck.case_path);
    if (fuzz::lattice_sites_bound(cf) <= kMaxSites) {
      bridge::resolve_bond_targets(cf);
      pm::RunPlan plan = pm::make_run_plan(cf);
      plan.simulation->restore(std::move(ck.simulation));
      for (int k = 0; k < kSteps; ++k)
        plan.simulation->step();
    }
  } catch (const pm::Error&) {
  } catch (const std::exception& e) {
    fuzz::unexpected("fuzz_checkpoint", e);
  } catch (...) {
    fuzz::unexpected("fuzz_checkpoint");
  }
  std::remove(path.c_str());
  return 0;
}
