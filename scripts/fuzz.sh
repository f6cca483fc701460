#!/usr/bin/env bash
# Runs every libFuzzer target of build-asan/ (scripts/sanitize.sh builds them) for a bounded
# time each, starting from the seed corpus in fuzz/corpus/. A crash, leak, hang or sanitizer
# report fails the run; the input that caused it is saved under build-asan/fuzz-artifacts/ and
# should be added to fuzz/regressions/<target>/ (it then runs in every build's test suite).
# Usage: scripts/fuzz.sh [seconds per target (default 60)]; FUZZ_SEED (default 1) fixes the
# mutation sequence so that a CI run can be repeated; set another seed to explore further.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export LSAN_OPTIONS=suppressions=$PWD/tests/sanitizers.supp:print_suppressions=0
# One target a core at a time: each is one single-threaded process for a fixed time.
targets=(study motion_text motion_at2 motion_mat)
for target in "${targets[@]}"; do
  bin=build-asan/fuzz/fuzz_$target
  [ -x "$bin" ] || { echo "fuzz: $bin missing (run scripts/sanitize.sh first)" >&2; exit 1; }
done
fuzz_one() {
  local target=$1
  local work=build-asan/fuzz-corpus/$target artifacts=build-asan/fuzz-artifacts/$target/ status=0
  mkdir -p "$work" "$artifacts"
  rm -f "build-asan/fuzz-$target.status"
  "build-asan/fuzz/fuzz_$target" -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts" "$work" "fuzz/corpus/$target" \
    > "build-asan/fuzz-$target.log" 2>&1 || status=$?
  echo "$status" > "build-asan/fuzz-$target.status"
}
pids=()
for i in "${!targets[@]}"; do
  fuzz_one "${targets[$i]}" &
  pids[$i]=$!
  # At most nproc at once: wait for the oldest running one before starting another.
  if [ $(( (i + 1) % $(nproc) )) -eq 0 ]; then wait "${pids[$((i + 1 - $(nproc)))]}" || true; fi
done
wait
passed=0
failed=0
for i in "${!targets[@]}"; do
  target=${targets[$i]}
  if [ "$(cat "build-asan/fuzz-$target.status" 2>/dev/null)" = 0 ]; then
    echo "fuzz $target: ok ($(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "build-asan/fuzz-$target.log" | grep -o '[0-9]*$') inputs in ${seconds} s)"
    passed=$((passed + 1))
  else
    echo "fuzz $target: FAILED; see build-asan/fuzz-$target.log and build-asan/fuzz-artifacts/$target/" >&2
    tail -n 40 "build-asan/fuzz-$target.log" >&2
    failed=$((failed + 1))
  fi
done
echo "fuzz: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
