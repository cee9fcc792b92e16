#!/usr/bin/env bash
# Benchmark of `experiment --jobs N` (docs/performance-scale.md): a 16-run experiment (a seeded
# random 40x40 maze, 8 cooperative robots, 5 trials) with --jobs 1 and with --jobs N, wall time of
# the whole command, REPEAT times interleaved; prints every time, the best of each and the speed-up
# of the bests, and checks that both wrote the same CSV and stdout. Run it on an otherwise idle
# machine (on the shared development machine: under `locked`).
# Usage: scripts/bench-experiment-jobs.sh [COOPDYNA_CLI] [N] [REPEAT]   (defaults:
#        build/app/coopdyna-cli, nproc, 3)
set -euo pipefail
cd "$(dirname "$0")/.."
cli=$(realpath "${1:-build/app/coopdyna-cli}")
jobs=${2:-$(nproc)}
repeat=${3:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cli" maze generate --kind random --rows 40 --cols 40 --density 0.2 --robots 8 --seed 1 \
  --out "$work/r40.maze" >/dev/null
run() { # $1 = --jobs; prints the wall time in seconds
  local start=$EPOCHREALTIME
  "$cli" experiment --maze "$work/r40.maze" --robots 8 --trials 5 --runs 16 --gamma 0.98 \
    --jobs "$1" --csv "$work/legs-$1.csv" >"$work/out-$1.txt" 2>/dev/null
  awk -v now="$EPOCHREALTIME" -v then="$start" 'BEGIN { printf "%.2f", now - then }'
}
one=() many=()
for ((i = 1; i <= repeat; i++)); do
  one+=("$(run 1)")
  many+=("$(run "$jobs")")
done
cmp -s "$work/legs-1.csv" "$work/legs-$jobs.csv" || { echo "bench: the CSVs differ" >&2; exit 1; }
cmp -s "$work/out-1.txt" "$work/out-$jobs.txt" || { echo "bench: the outputs differ" >&2; exit 1; }
best() { printf '%s\n' "$@" | sort -g | head -n 1; }
b1=$(best "${one[@]}") bn=$(best "${many[@]}")
echo "experiment, 16 runs, --jobs 1: ${one[*]} s (best $b1 s)"
echo "experiment, 16 runs, --jobs $jobs: ${many[*]} s (best $bn s)"
awk -v a="$b1" -v b="$bn" -v n="$jobs" -v c="$(nproc)" \
  'BEGIN { printf "speed-up --jobs %d / --jobs 1: %.2fx on %d cores (same CSV and stdout)\n", n, a / b, c }'
