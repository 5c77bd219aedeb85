#!/usr/bin/env bash
# Sanitizer builds and their tests (called by scripts/test.sh, so CI runs them):
#   asan: AddressSanitizer + UndefinedBehaviorSanitizer (GCC) over the whole engine suite
#         (FEM, Python and bench are left out: deal.II and the interpreter are not built
#         with the sanitizers);
#   tsan: ThreadSanitizer with Clang and LLVM's libomp, with Archer (OMP_TOOL_LIBRARIES) so
#         TSan understands OpenMP's synchronisation, over the OpenMP tests. GCC's libgomp is
#         not instrumented and gives false positives, hence Clang here;
#   fuzz: the libFuzzer targets (Clang, ASan + UBSan) for a bounded time each
#         (scripts/fuzz.sh; PMFRAG_FUZZ_SECONDS per target, default 40: about 2 minutes
#         plus the build). A finding fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
start=$(date +%s)
cmake --preset asan >/dev/null
cmake --build --preset asan -j "$jobs"
ctest --preset asan -j "$jobs" --timeout 1800
mid=$(date +%s)
cmake --preset tsan >/dev/null
cmake --build --preset tsan -j "$jobs" --target test_pm_core test_golden test_fragments
ctest --preset tsan -j "$jobs" --timeout 1800
end=$(date +%s)
bash scripts/fuzz.sh "${PMFRAG_FUZZ_SECONDS:-40}"
fuzz_end=$(date +%s)
echo "sanitizers: asan $((mid - start)) s, tsan $((end - mid)) s, fuzz $((fuzz_end - end)) s"
