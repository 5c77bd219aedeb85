#!/usr/bin/env bash
# Fresh machine -> installed, built, whole test suite run. CI calls this (.ci/run).
# Two builds: `release` (-march=native: the AVX-512 bond kernel where the CPU has it) and
# `portable` (no -march=native: the generic kernel every other CPU runs), each with its tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --preset release -j "$(nproc)" --timeout 900
cmake --preset portable >/dev/null
cmake --build --preset portable -j "$(nproc)"
ctest --preset portable -j "$(nproc)" --timeout 900
# Sanitizers: ASan + UBSan over the engine suite, TSan (Clang, libomp, Archer) over the
# OpenMP tests.
bash scripts/sanitizers.sh
