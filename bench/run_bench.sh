#!/usr/bin/env bash
# pmfrag vs LAMMPS on the same 2-D hexagonal (7,14) lattice, measured in the same run.
#
#   bench/run_bench.sh            # full: ~10 min on the 2-core VM (see doc/benchmarks.md)
#   PM_REPS=2 LAMMPS_REPS=1 bench/run_bench.sh   # quicker
#   PEERS=none bench/run_bench.sh                # pmfrag only (or --no-peers): no lammps needed
#   LOADED=0 ...                                 # without the loaded scenario
#   BIND=1 ...                                   # pin threads one per core (as before 2026-12-12)
#
# 1. builds build/release (preset "release", -j2) if bench_lattice is missing or stale;
# 2. runs bench_lattice (hex 1e4/1e5/1e6, BCC 1e5; 1 and 2 OpenMP threads and "2t", 2 threads
#    with the runner's adaptive thread count; PM_REPS timed repetitions of >= 1 s each,
#    interleaved over thread counts; with the loaded scenario each timing is repeated with one
#    competing busy process forked by bench_lattice and ended by its pid). The OpenMP wait
#    policy is pmfrag's default unless OMP_WAIT_POLICY or GOMP_SPINCOUNT is set; threads are
#    not pinned (pmfrag's default) unless BIND=1;
# 3. runs the LAMMPS peer (shared/bench/peers/run_lammps.sh) LAMMPS_REPS times, interleaved:
#    bond/table and mie/cut at N = 1e6 on 1 rank, bond/table at N = 1e5 on 1 and 2 ranks;
# 4. prints a markdown table (bench/summarize_bench.py) with medians, min/max and ratios.
# Everything lands in build/release/bench-results/<timestamp>/ (PEER_RESULTS points there,
# since shared/ is read-only). Not part of the test suite: it is slow and needs lammps.
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD="$ROOT/build/release"
PM_REPS=${PM_REPS:-5}
LAMMPS_REPS=${LAMMPS_REPS:-3}
LOADED=${LOADED:-1}
BIND=${BIND:-0}
[[ "${1:-}" == "--no-peers" ]] && PEERS=none
if [[ "${PEERS:-}" == none ]]; then
  :
elif [[ -z "${PEERS:-}" ]]; then
  for cand in "$ROOT/../shared/bench/peers" "/work/shared/bench/peers"; do
    [[ -x "$cand/run_lammps.sh" ]] && PEERS=$(cd "$cand" && pwd) && break
  done
fi
if [[ "${PEERS:-}" != none ]]; then
  [[ -n "${PEERS:-}" && -x "$PEERS/run_lammps.sh" ]] || {
    echo "run_bench: set PEERS to the folder holding run_lammps.sh (or PEERS=none)" >&2; exit 2; }
  command -v lmp >/dev/null || { echo "run_bench: lmp not found (PMFRAG_WITH_PEERS=1 scripts/setup.sh, or PEERS=none)" >&2; exit 2; }
fi
command -v /usr/bin/time >/dev/null || { echo "run_bench: /usr/bin/time not found" >&2; exit 2; }

T_START=$(date +%s)
OUT="$BUILD/bench-results/$(date +%Y%m%d-%H%M%S)"

# 1. Build (ninja only rebuilds what changed).
if [[ ! -f "$BUILD/build.ninja" ]]; then
  (cd "$ROOT" && cmake --preset release >/dev/null)
fi
(cd "$ROOT" && cmake --build --preset release -j2 --target bench_lattice >/dev/null)
mkdir -p "$OUT/peer"
echo "wait policy: OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-unset} GOMP_SPINCOUNT=${GOMP_SPINCOUNT:-unset} (unset: pmfrag's default)" >"$OUT/policy.txt"

{
  echo "date: $(date -Is)"
  echo "host: $(uname -n) $(uname -r)"
  echo "cpu: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores"
  echo "git: $(git -C "$ROOT" rev-parse --short HEAD)$(git -C "$ROOT" diff --quiet HEAD -- pm bench || echo '-dirty')"
  echo "compiler: $(c++ --version | head -1)"
  echo "uptime before: $(uptime)"
} | tee "$OUT/machine.txt"

# 2. pmfrag. BIND=1 pins the threads one per core (as OpenMPI pins the LAMMPS ranks).
echo "== pmfrag bench_lattice (PM_REPS=$PM_REPS, LOADED=$LOADED, BIND=$BIND)"
bench_args=(--reps "$PM_REPS" --threads 1,2,2t)
((LOADED)) && bench_args+=(--loaded)
if ((BIND)); then
  OMP_PROC_BIND=close OMP_PLACES=cores "$BUILD/bench/bench_lattice" "${bench_args[@]}" | tee "$OUT/pmfrag.txt"
else
  "$BUILD/bench/bench_lattice" "${bench_args[@]}" | tee "$OUT/pmfrag.txt"
fi

if [[ "${PEERS:-}" == none ]]; then
  echo "uptime after: $(uptime)" | tee -a "$OUT/machine.txt"
  T_END=$(date +%s)
  /usr/bin/python3 "$ROOT/bench/summarize_bench.py" "$OUT/pmfrag.txt" | tee "$OUT/summary.md"
  echo
  echo "run_bench: $((T_END - T_START)) s in all (no peers); results in $OUT"
  exit 0
fi

# 3. LAMMPS, repetitions interleaved over the cases.
echo "== LAMMPS peer (LAMMPS_REPS=$LAMMPS_REPS, $PEERS)"
CASES=("1000000 1 table" "1000000 1 mie" "100000 1 table" "100000 2 table")
for ((r = 1; r <= LAMMPS_REPS; ++r)); do
  for c in "${CASES[@]}"; do
    read -r n np style <<<"$c"
    line=$(PEER_RESULTS="$OUT/peer" "$PEERS/run_lammps.sh" "$n" "$np" "$style")
    echo "$line rep=$r" | tee -a "$OUT/lammps_runs.txt"
  done
done
echo "uptime after: $(uptime)" | tee -a "$OUT/machine.txt"

# 4. Table.
T_END=$(date +%s)
/usr/bin/python3 "$ROOT/bench/summarize_bench.py" "$OUT/pmfrag.txt" "$OUT/lammps_runs.txt" | tee "$OUT/summary.md"
echo
echo "run_bench: $((T_END - T_START)) s in all; results in $OUT"
