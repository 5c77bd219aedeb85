// Fuzz target: case text -> pm::open_case_text (CaseFile, bond targets resolved) -> RunPlan ->
// the stored case -> a few steps.
// Must not crash, hang or allocate without bound; every failure must be a pm::Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "open/open_case.hpp"
#include "pm/errors.hpp"

namespace {
// A few thousand particles build and step in well under a millisecond each.
constexpr double kMaxSites = 4000;
constexpr int kSteps = 3;
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 32768)
    return -1; // cases are short; long inputs only slow the search
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // Relative CSV paths resolve against the repository's cases/ folder.
    const pm::CaseFile cf = pm::open_case_text(text, PMFRAG_SOURCE_DIR "/cases/fuzz.toml");
    if (!(fuzz::lattice_sites_bound(cf) <= kMaxSites))
      return 0;
    pm::RunPlan plan = pm::make_run_plan(cf);
    // The stored case (run file, checkpoint) must open again as it is.
    const std::string stored = pm::resolved_case_toml(plan, 1);
    try {
      (void)pm::open_case_text(stored, cf.path);
    } catch (const pm::Error& e) {
      fuzz::unexpected("fuzz_case (the stored case does not reopen)", e);
    }
    for (std::uint64_t k = 0; k < plan.steps && k < kSteps; ++k)
      plan.simulation->step();
  } catch (const pm::Error&) {
  } catch (const std::exception& e) {
    fuzz::unexpected("fuzz_case", e);
  } catch (...) {
    fuzz::unexpected("fuzz_case");
  }
  return 0;
}
