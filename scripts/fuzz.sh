#!/usr/bin/env bash
# Bounded libFuzzer run of every fuzz target (doc/robustness.md), one process per target:
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]      default 40 s each, all three targets
# The short default is what CI runs (scripts/sanitizers.sh, about 2 minutes); for a long
# search, e.g. an hour per target:  scripts/fuzz.sh 3600
# Builds the "fuzz" preset (Clang, ASan + UBSan + libFuzzer). The growing corpora live in
# build/fuzz/corpus/TARGET (seeded from fuzz/corpus/case, and from the checkpoint and run
# file of fuzz/seeds/tiny_impact.toml, made here); findings go to build/fuzz/artifacts/ and
# make the script fail. A finding is fixed with a regression test holding its input.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-40}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_case fuzz_checkpoint fuzz_run_file)
root=$PWD
build=$root/build/fuzz
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)" --target "${targets[@]}" pmfrag
# allocator_may_return_null: an impossible request (HDF5 sizing a buffer from a corrupted
# header) returns NULL as malloc does in a normal build, and HDF5 reports the failure.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1
export LSAN_OPTIONS=suppressions=$root/fuzz/lsan.supp:print_suppressions=0
mkdir -p "$build/corpus" "$build/artifacts"
# Seed files of the binary targets: a checkpoint and a run file of a tiny fracturing run.
seeds=$build/seeds
if [ ! -f "$seeds/tiny_impact.checkpoint.h5" ]; then
  rm -rf "$seeds" && mkdir -p "$seeds"
  ASAN_OPTIONS=detect_leaks=0 "$build/apps/pmfrag" run fuzz/seeds/tiny_impact.toml --out "$seeds" \
    --checkpoint-every 2e-6 --threads 1 2>/dev/null
fi
status=0
for t in "${targets[@]}"; do
  corpus=$build/corpus/$t
  mkdir -p "$corpus"
  extra=()
  case $t in
    fuzz_case) cp -n fuzz/corpus/case/*.toml "$corpus/" || true; extra=(-dict=fuzz/case.dict) ;;
    fuzz_checkpoint) cp -n "$seeds/tiny_impact.checkpoint.h5" "$corpus/" || true ;;
    fuzz_run_file) cp -n "$seeds/tiny_impact.h5" "$corpus/" || true ;;
  esac
  # rss/malloc limits: any input that makes a target allocate more is a finding (unbounded
  # allocation); timeout: any input that takes longer is a finding (a hang).
  log=$build/artifacts/$t.log
  if OMP_NUM_THREADS=1 "$build/fuzz/$t" "${extra[@]}" -max_total_time="$seconds" -timeout=20 \
      -rss_limit_mb=2048 -malloc_limit_mb=1024 -max_len=65536 -print_final_stats=1 \
      -artifact_prefix="$build/artifacts/$t-" "$corpus" >"$log" 2>&1; then
    echo "fuzz: $t: $(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$') executions in ${seconds} s, corpus $(ls "$corpus" | wc -l) inputs, no finding"
  else
    status=1
    echo "fuzz: $t: FINDING (see $log and $build/artifacts/$t-*)"
    tail -40 "$log"
  fi
done
exit $status
