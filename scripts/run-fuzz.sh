#!/usr/bin/env bash
# Runs every libFuzzer target of a TRAJFUSE_FUZZ build for SECONDS each
# (tests/fuzz/README.md). `make fuzz` (FUZZ_TIME, default 600) and `make test`
# (10 s each) call it.
#   scripts/run-fuzz.sh BUILD_DIR SECONDS
# Each target starts from its seed corpus in tests/fuzz/corpus/<target>/; new
# inputs it finds go to BUILD_DIR/fuzz/corpus/<target>/ (kept between runs,
# never into the source tree), a finding to BUILD_DIR/fuzz/findings/.
# An input that runs longer than 20 s is a hang (docs/validation.md: bad input
# is exit 2 within 20 s). Exit 0 when no target found anything, 1 otherwise.
set -uo pipefail
build=${1:?usage: run-fuzz.sh BUILD_DIR SECONDS}
seconds=${2:?usage: run-fuzz.sh BUILD_DIR SECONDS}
root=$(cd "$(dirname "$0")/.." && pwd)
targets=(fuzz_samples fuzz_predictions fuzz_checkpoints fuzz_configs fuzz_tracks_csv fuzz_nuscenes)
mkdir -p "$build/fuzz/findings"
failed=()
printf '%-18s %10s %10s %8s  %s\n' target runs exec/s corpus result
for t in "${targets[@]}"; do
  exe="$build/tests/fuzz/$t"
  if [ ! -x "$exe" ]; then echo "run-fuzz: $exe is missing (build the fuzz_targets target first)" >&2; exit 2; fi
  work="$build/fuzz/corpus/$t"
  mkdir -p "$work"
  log="$build/fuzz/$t.log"
  # -seed fixes the mutation stream; -rss_limit_mb turns runaway memory into a finding.
  TMPDIR="$build/fuzz" "$exe" -max_total_time="$seconds" -seed=1 -timeout=20 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$build/fuzz/findings/$t-" "$work" "$root/tests/fuzz/corpus/$t" \
    > "$log" 2>&1
  rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  size=$(find "$work" -type f | wc -l)
  if [ $rc -eq 0 ]; then result=ok; else result="FINDING (exit $rc), see $log"; failed+=("$t"); fi
  printf '%-18s %10s %10s %8s  %s\n' "$t" "${runs:-?}" "${rate:-?}" "$size" "$result"
done
rm -rf "$build"/fuzz/trajfuse-fuzz-*
if [ ${#failed[@]} -gt 0 ]; then
  echo "run-fuzz: findings in ${failed[*]}: the inputs are in $build/fuzz/findings/" >&2
  exit 1
fi
