#!/usr/bin/env bash
# Fresh machine -> installed, built, whole test suite run. CI calls this (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --preset release -j "$(nproc)" --timeout 900
