#!/usr/bin/env bash
# Runs a sweep as a Slurm job array on a one-node cluster this script starts
# and stops itself (slurm_cluster.sh), and checks the merged summary against
# a single-machine sweep of the same config, byte for byte.
#   test_slurm_sweep.sh TRAJFUSE SOURCE_DIR complete      all shards succeed
#   test_slurm_sweep.sh TRAJFUSE SOURCE_DIR failed-shard  shard 1 fails on purpose:
#       the others' results stay, the merge names the missing shard, and
#       resubmitting runs shard 1 only and completes the sweep
set -uo pipefail
TRAJFUSE=$1
SOURCE=$2
MODE=${3:-complete}
CONFIG=$SOURCE/configs/sweeps/smoke.yaml
LIMIT=${SLURM_TEST_TIMEOUT:-240}   # s to wait for the array and the merge

here=$(cd "$(dirname "$0")" && pwd)
source "$here/slurm_cluster.sh"
WORK=$(mktemp -d /tmp/trajfuse-slurm-test.XXXXXX)
cleanup() {
  stop_cluster
  rm -rf "$WORK"
}
trap cleanup EXIT

fail() {
  echo "FAIL: $*" >&2
  for f in "$WORK"/root/slurm/logs/*.out; do [ -f "$f" ] && { echo "== $f" >&2; tail -5 "$f" >&2; }; done
  exit 1
}

# Waits until the merge job has ended (it runs last: afterany on the array).
wait_for_job() {
  local job=$1 i state
  for ((i = 0; i < LIMIT * 2; i++)); do
    state=$(squeue -h -j "$job" -o '%T' 2>/dev/null)
    [ -z "$state" ] && return 0
    sleep 0.5
  done
  fail "job $job still '$state' after $LIMIT s"
}

submit() {
  local out
  out=$(bash "$WORK/root/slurm/submit.sh") || fail "submit.sh failed: $out"
  echo "$out" >&2
  SUBMIT_OUT=$out
  MERGE_JOB=$(echo "$out" | sed -n 's/^submitted the merge as job \([0-9]*\).*/\1/p')
  [ -n "$MERGE_JOB" ] || fail "no merge job in: $out"
}

start_cluster || fail "cannot start the test cluster"
export TRAJFUSE_CACHE_DIR=${TRAJFUSE_CACHE_DIR:-$WORK/cache}

# The reference: the same sweep on this machine.
"$TRAJFUSE" sweep --config "$CONFIG" --out "$WORK/single" --jobs 2 2>"$WORK/single.log" || fail "single-machine sweep: $(tail -3 "$WORK/single.log")"

"$TRAJFUSE" sweep --config "$CONFIG" --emit slurm --out "$WORK/root" 2>/dev/null || fail "--emit slurm failed"
grep -q -- '--array=0-2' "$WORK/root/slurm/shard.sbatch" || fail "shard.sbatch is not an array of 3"
grep -q -- '--mem=1G' "$WORK/root/slurm/shard.sbatch" || fail "shard.sbatch lacks the config's memory"

if [ "$MODE" = failed-shard ]; then
  # A file where shard 1's folder should go: its `sweep --out` fails (exit 2).
  echo "in the way" > "$WORK/root/shard-1"
fi

submit
wait_for_job "$MERGE_JOB"

if [ "$MODE" = failed-shard ]; then
  [ ! -e "$WORK/root/merged/summary.json" ] || fail "the merge wrote a summary with a shard missing"
  grep -q "missing shards 1 of 3" "$WORK/root/slurm/logs/merge.out" || fail "the merge did not name shard 1: $(cat "$WORK/root/slurm/logs/merge.out")"
  for i in 0 2; do
    grep -q '"all_ok": true' "$WORK/root/shard-$i/sweep.json" || fail "shard $i did not finish"
  done
  before0=$(sha256sum "$WORK/root/shard-0/sweep.json")
  rm "$WORK/root/shard-1"
  submit
  echo "$SUBMIT_OUT" | grep -q "submitted shards 1 of 3 " || fail "resubmission ran more than shard 1: $SUBMIT_OUT"
  wait_for_job "$MERGE_JOB"
  [ "$(sha256sum "$WORK/root/shard-0/sweep.json")" = "$before0" ] || fail "shard 0 was run again"
fi

for f in summary.json summary.md summary.csv; do
  [ -f "$WORK/root/merged/$f" ] || fail "no merged $f: $(cat "$WORK/root/slurm/logs/merge.out" 2>/dev/null)"
  cmp -s "$WORK/root/merged/$f" "$WORK/single/$f" || fail "merged $f differs from the single-machine sweep"
done
jobs=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["counts"]["ok"])' "$WORK/root/merged/summary.json")
[ "$jobs" = 7 ] || fail "merged summary has $jobs ok jobs, expected 7"
echo "slurm sweep ($MODE): 7 jobs in 3 array tasks, merged summary equals the single-machine one"
