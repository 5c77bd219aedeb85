#!/usr/bin/env bash
# Fresh machine -> installed, built, and the default demo case run end to end.
# Output: out/demo/drop_weight_hex.{h5,xmf} and drop_weight_hex_series.csv, and the report
# of the run directory: out/demo/report/report.html (+ report.md, figures/; doc/report.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
./build/release/apps/pmfrag run cases/drop_weight_hex.toml --out out/demo --overwrite
/usr/bin/python3 scripts/plot_frames.py out/demo/drop_weight_hex.h5 --out out/demo/pictures --colour damage
./build/release/apps/pmfrag report out/demo
