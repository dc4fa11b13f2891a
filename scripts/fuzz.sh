#!/usr/bin/env bash
# Runs every libFuzzer target of tests/fuzz for a while from its seed corpus (docs/reliability.md,
# "Fuzzing"). The build must exist: CC=clang CXX=clang++ cmake -S . -B build-fuzz -DRDOGM_FUZZ=ON
# -DRDOGM_BUILD_TESTS=OFF -DRDOGM_BUILD_BENCH=OFF && cmake --build build-fuzz --target fuzz.
# Usage: scripts/fuzz.sh [BUILD_DIR] [SECONDS_PER_TARGET] [TARGET...]
#   defaults: build-fuzz, $RDOGM_FUZZ_SECONDS or 60, every target; $RDOGM_FUZZ_JOBS (2) targets run
#   at the same time.
# New inputs go to BUILD_DIR/fuzz-corpus/<target> (the seeds in tests/fuzz/corpus are only read),
# a crashing input to BUILD_DIR/fuzz-artifacts/<target>/crash-*. Exit 1 when any target crashed,
# leaked, hung (> 10 s on one input) or ran out of memory.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-build-fuzz}"
seconds="${2:-${RDOGM_FUZZ_SECONDS:-60}}"
shift $(( $# < 2 ? $# : 2 ))
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(radarscenes_json radarscenes_hdf5 ros2_input radar_scan radar_pcd)
fi
case "$build" in /*) ;; *) build="$root/$build" ;; esac
export LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
jobs="${RDOGM_FUZZ_JOBS:-2}"
# One target: returns non-zero on a finding; its summary line goes to BUILD_DIR/fuzz-artifacts/<t>/.
run_target() {
  local t="$1" exe="$build/fuzz/fuzz_$1" corpus="$build/fuzz-corpus/$1"
  local artifacts="$build/fuzz-artifacts/$1" start runs cov
  mkdir -p "$corpus" "$artifacts"
  local log="$artifacts/run.log"
  start=$(date +%s)
  # A fixed seed (RDOGM_FUZZ_SEED, 1): every run explores the same mutation sequence from the
  # seeds, so what one machine passed the next repeats (a faster one gets further).
  if "$exe" -seed="${RDOGM_FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$artifacts/" "$corpus" "$root/tests/fuzz/corpus/$t" >"$log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1)
    printf '%s\n' "fuzz_$t: ok, ${runs:-?} runs in $(( $(date +%s) - start )) s, $cov"
  else
    echo "fuzz_$t: FAILED (log $log)" >&2
    grep -E 'ERROR|SUMMARY|finding|runtime error|terminate called|what\(\)|Test unit written' "$log" | head -10 >&2 || true
    return 1
  fi
}
for t in "${targets[@]}"; do
  [ -x "$build/fuzz/fuzz_$t" ] || { echo "fuzz.sh: $build/fuzz/fuzz_$t not built" >&2; exit 2; }
done
# RDOGM_FUZZ_JOBS targets at a time (2: one per core of this machine; each target is one process
# with one thread, so each still gets its full SECONDS of one core).
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  mkdir -p "$build/fuzz-artifacts/$t"
  rm -f "$build/fuzz-artifacts/$t/status"
  status="$build/fuzz-artifacts/$t/status"
  (if run_target "$t"; then echo ok >"$status"; else echo failed >"$status"; fi) &
done
wait
failed=()
for t in "${targets[@]}"; do
  [ "$(cat "$build/fuzz-artifacts/$t/status" 2>/dev/null)" = ok ] || failed+=("$t")
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in ${failed[*]}" >&2
  exit 1
fi
