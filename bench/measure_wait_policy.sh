#!/usr/bin/env bash
# The OpenMP wait-policy sweep behind pm::kSpinCount (doc/benchmarks.md, "Threads on a busy
# machine"): 1 vs 2 threads, unloaded and loaded (one competing busy process started here and
# ended by its pid), under libgomp's default, OMP_WAIT_POLICY=passive and GOMP_SPINCOUNT in
# {1000, 10000, 100000}. Configurations are interleaved within each repetition, so they see
# the same background load.
#
#   bench/measure_wait_policy.sh cli   [REPS]   # pmfrag run on cases/drop_weight_hex.toml and
#                                               # cases/bcc_extension_3d.toml (wall time)
#   bench/measure_wait_policy.sh bench [REPS]   # bench_lattice --loaded, every lattice
#
# Prints one line per run ("cli ..." or bench_lattice's RESULT lines tagged policy=...), then
# medians (bench/summarize_wait_policy.py). "default" is libgomp's own default (pmfrag's is
# bypassed with PMFRAG_WAIT_POLICY_APPLIED=1); "pmfrag" sets nothing (pmfrag's default).
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD="$ROOT/build/release"
MODE=${1:-cli}
REPS=${2:-3}
TIMEOUT=${TIMEOUT:-60} # [s] per pmfrag run; a run cut off is recorded as wall=TIMEOUT+ (timeout=1)
POLICIES=${POLICIES:-"default passive spin1000 spin10000 spin100000"}
OUT=${OUT:-"$BUILD/wait-policy/$MODE-$(date +%Y%m%d-%H%M%S)"}
mkdir -p "$OUT"
LOG="$OUT/runs.txt"
PMFRAG=${PMFRAG:-"$BUILD/apps/pmfrag"}
BENCH=${BENCH:-"$BUILD/bench/bench_lattice"}

policy_env() { # prints the env assignments of a policy
  case "$1" in
  default) echo "PMFRAG_WAIT_POLICY_APPLIED=1" ;;
  pmfrag) echo "PMFRAG_SWEEP=1" ;; # nothing set: pmfrag's own default (pm::kSpinCount)
  passive) echo "OMP_WAIT_POLICY=passive" ;;
  spin*) echo "GOMP_SPINCOUNT=${1#spin}" ;;
  *) echo "unknown policy $1" >&2; exit 2 ;;
  esac
}

COMP_PID=
start_load() {
  /usr/bin/python3 -c 'while True: pass' &
  COMP_PID=$!
  sleep 0.1
}
stop_load() {
  kill "$COMP_PID"
  wait "$COMP_PID" 2>/dev/null || true
  COMP_PID=
}
trap '[[ -n "$COMP_PID" ]] && kill "$COMP_PID" 2>/dev/null || true' EXIT

echo "# $MODE sweep, $REPS repetitions, policies: $POLICIES; $(nproc) cores" | tee "$LOG"
echo "# uptime before: $(uptime)" | tee -a "$LOG"
for ((r = 1; r <= REPS; ++r)); do
  for pol in $POLICIES; do
    envs=$(policy_env "$pol")
    if [[ $MODE == cli ]]; then
      for c in drop_weight_hex bcc_extension_3d; do
        for th in 1 2; do
          for load in 0 1; do
            la=$(cut -d' ' -f1-3 /proc/loadavg)
            ((load)) && start_load
            t0=$(date +%s.%N)
            rc=0
            env $envs timeout "$TIMEOUT" "$PMFRAG" run "$ROOT/cases/$c.toml" --out "$OUT/out-$c" \
              --threads "$th" --overwrite --no-progress >/dev/null 2>"$OUT/last.err" || rc=$?
            t1=$(date +%s.%N)
            cut=0
            [[ $rc == 124 ]] && cut=1
            [[ $rc != 0 && $rc != 124 ]] && { echo "pmfrag failed:"; cat "$OUT/last.err"; exit 1; }
            ((load)) && stop_load
            echo "cli case=$c policy=$pol threads=$th load=$([[ $load == 1 ]] && echo loaded || echo unloaded) wall=$(echo "$t1 - $t0" | bc) timeout=$cut rep=$r loadavg=$(echo $la | tr ' ' '/')" | tee -a "$LOG"
          done
        done
      done
    else
      env $envs "$BENCH" --loaded --reps 1 --seconds "${SECONDS_PER:-0.5}" |
        sed -n "s/^RESULT /RESULT policy=$pol rep=$r /p" | tee -a "$LOG"
    fi
  done
done
echo "# uptime after: $(uptime)" | tee -a "$LOG"
/usr/bin/python3 "$ROOT/bench/summarize_wait_policy.py" "$LOG" | tee "$OUT/summary.md"
