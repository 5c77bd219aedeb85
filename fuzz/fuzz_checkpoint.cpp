// Fuzz target: a mutated checkpoint file -> pm::open_checkpoint -> pm::resume_plan, the restart
// path of `pmfrag run --restart` and Python (its case rebuilt, the state put back, a few steps).
// HDF5 on garbage must give a pm::OutputError, a state that does not fit the model a
// pm::ModelError; never a crash, a hang or an unbounded allocation.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

#include "fuzz_support.hpp"
#include "open/open_case.hpp"
#include "pm/errors.hpp"

namespace {
constexpr double kMaxSites = 4000;
constexpr int kSteps = 3;
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > (1u << 20))
    return -1;
  const std::string path = fuzz::write_scratch("checkpoint.h5", data, size);
  try {
    pm::OpenedCheckpoint ck = pm::open_checkpoint(path);
    if (fuzz::lattice_sites_bound(ck.case_file) <= kMaxSites) {
      pm::ResumedPlan r = pm::resume_plan(std::move(ck));
      for (int k = 0; k < kSteps; ++k)
        r.plan.simulation->step();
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
