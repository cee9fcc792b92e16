#!/usr/bin/env bash
# The sweep on a real Slurm cluster (docs/cluster.md): starts the single-node cluster of
# scripts/slurm-local.sh, runs a small sweep (3 mazes x 2 team sizes x 2 loss rates x 3 runs = 36
# jobs) on this machine, writes its job array with `sweep slurm`, runs shard 3 beforehand (its
# task must skip it), submits the array with the merge as a dependent job (afterok), waits
# (bounded), and checks that the merged file is the one-machine file byte for byte and that
# `sweep merge` refuses a missing shard. Needs root and the packages of
# scripts/setup-debian.sh --cluster. CI stage `slurm`.
# Usage: scripts/test-slurm.sh [COOPDYNA_CLI]   (default build/app/coopdyna-cli)
# Environment: TEST_SLURM_TIMEOUT (seconds to wait for the array, default 600).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
cli=$(realpath "${1:-build/app/coopdyna-cli}")
[ -x "$cli" ] || { echo "test-slurm: $cli is not built (cmake --build --preset default)" >&2; exit 2; }
if [ -z "${TEST_SLURM_INSIDE:-}" ]; then
  TEST_SLURM_INSIDE=1 exec "$root/scripts/slurm-local.sh" "$root/scripts/test-slurm.sh" "$cli"
fi

work=$(mktemp -d /tmp/test-slurm.XXXXXX)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() {
  echo "test-slurm: FAILED: $*" >&2
  for log in "$work"/array/*.out; do
    [ -f "$log" ] && { echo "--- $log" >&2; cat "$log" >&2; }
  done
  exit 1
}
seconds() { awk -v now="$EPOCHREALTIME" -v then="$1" 'BEGIN { printf "%.1f", now - then }'; } # since $1

cat >study.json <<EOF
{ "mazes": ["$root/resources/mazes/dyna-maze.maze",
            {"kind": "random", "rows": 12, "cols": 12, "density": 0.2, "seed": 3},
            {"kind": "rooms", "rows": 12, "cols": 12, "seed": 4}],
  "robots": [2, 3], "loss": [0, 0.5], "trials": 2, "runs": 3 }
EOF
shards=4

start=$EPOCHREALTIME
"$cli" sweep --config study.json --out one-machine.csv --jobs "$(nproc)" >/dev/null
one_machine=$(seconds "$start")
rows=$(($(wc -l <one-machine.csv) - 1))
jobs=$(tail -n 1 one-machine.csv | cut -d, -f1)
[ "$jobs" = 35 ] || fail "the one-machine sweep's last job is $jobs, not 35 (36 jobs)"

"$cli" sweep slurm --config study.json --shards "$shards" --out-dir "$work/array" \
  --time 00:10:00 --cpus-per-task 1 >slurm.txt
grep -qx "sbatch $work/array/sweep.sbatch" slurm.txt || fail "no sbatch command printed: $(cat slurm.txt)"
grep -q -- "--array=1-$shards" array/sweep.sbatch || fail "no --array=1-$shards in sweep.sbatch"

# Shard 3 done beforehand (as after a first submission): its task must find it complete.
"$cli" sweep --config study.json --shard "3/$shards" --out array/shard-3.csv --jobs 1 >/dev/null

start=$EPOCHREALTIME
array=$(sbatch --parsable "$work/array/sweep.sbatch")
merge=$(sbatch --parsable --dependency="afterok:$array" "$work/array/merge.sh")
echo "test-slurm: submitted array $array ($shards tasks) and merge $merge (afterok)"
deadline=$((SECONDS + ${TEST_SLURM_TIMEOUT:-600}))
array_done=
while [ -n "$(squeue -h -j "$array,$merge" 2>/dev/null)" ]; do
  [ -z "$array_done" ] && [ -z "$(squeue -h -j "$array" 2>/dev/null)" ] && array_done=$(seconds "$start")
  [ "$SECONDS" -lt "$deadline" ] || { squeue; fail "array or merge not done after ${TEST_SLURM_TIMEOUT:-600} s"; }
  sleep 0.5
done
[ -n "$array_done" ] || array_done=$(seconds "$start")
total=$(seconds "$start")
# Every task and the merge ran to the end with exit code 0.
states=$(scontrol -o show job "$array"; scontrol -o show job "$merge")
tasks=$(grep -c 'JobState=COMPLETED.* ExitCode=0:0' <<<"$states" || true)
[ "$tasks" = $((shards + 1)) ] ||
  fail "$tasks of $shards tasks and the merge completed: $(grep -o 'JobId=[^ ]*\|ArrayTaskId=[^ ]*\|JobState=[^ ]*\|ExitCode=[^ ]*' <<<"$states" | paste -sd' ')"

grep -q "shard 3/$shards: $work/array/shard-3.csv is complete" array/slurm-"${array}"_3.out ||
  fail "task 3 did not skip its finished shard"
cmp one-machine.csv array/sweep.csv || fail "the merged shards differ from the one-machine sweep"
echo "test-slurm: merged $shards shards = one-machine sweep, byte for byte ($rows rows, 36 jobs)"

# A missing shard is refused, naming it, and nothing is written.
set +e
"$cli" sweep merge --out missing.csv array/shard-1.csv array/shard-2.csv array/shard-4.csv 2>err.txt
status=$?
set -e
[ "$status" = 2 ] || fail "merge without shard 3 exited $status, not 2"
grep -q "shard 3 of 4 missing" err.txt || fail "merge without shard 3 said: $(cat err.txt)"
[ ! -e missing.csv ] || fail "merge without shard 3 wrote missing.csv"
echo "test-slurm: merge without shard 3 refused: $(cat err.txt)"

printf 'test-slurm: times: one machine (--jobs %d) %s s; array of %d tasks x 1 CPU on the %d-CPU node %s s from sbatch to the last task; with the dependent merge %s s\n' \
  "$(nproc)" "$one_machine" "$shards" "$(nproc)" "$array_done" "$total"
echo "test-slurm: passed"
