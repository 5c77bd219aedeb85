#!/usr/bin/env bash
# Sanitizer builds and their tests (called by scripts/test.sh, so CI runs them):
#   asan: AddressSanitizer + UndefinedBehaviorSanitizer (GCC) over the whole engine suite
#         (FEM, Python and bench are left out: deal.II and the interpreter are not built
#         with the sanitizers);
#   tsan: ThreadSanitizer with Clang and LLVM's libomp, with Archer (OMP_TOOL_LIBRARIES) so
#         TSan understands OpenMP's synchronisation, over the OpenMP tests. GCC's libgomp is
#         not instrumented and gives false positives, hence Clang here.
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
echo "sanitizers: asan $((mid - start)) s, tsan $((end - mid)) s"
