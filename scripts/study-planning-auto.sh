#!/usr/bin/env bash
# The `--planning auto` study (docs/planners.md and docs/rig.md, "Planning that fills the drive
# time"): on the simulated rig (the paper's two-robot arena, 2 cooperative robots), K = 100 fixed
# against --planning auto (at least K = 100), one run per seed, both with the decisions' timing.
# Prints per run the first trial at or below 1.2x the shortest path (and the trial from which every
# later trial stays there), the decisions' timing, each robot's planning rate and (auto) the
# planning shadows: the longest copy and how many intervals were swapped in or discarded. The rig runs
# TIME_SCALE rig seconds per wall second (--poses truth), so a drive of ~3 rig s leaves
# 3/TIME_SCALE wall seconds to plan. Run it on an otherwise idle machine (on the shared
# development machine: under `locked`); the fixed-K results do not depend on the machine.
# Usage: scripts/study-planning-auto.sh [COOPDYNA_CLI] [SEEDS] [TIME_SCALE] [TRIALS] [OUT_DIR]
#        (defaults: build/app/coopdyna-cli, "1 2 3 4 5", 50, 10, a temporary directory)
set -euo pipefail
cd "$(dirname "$0")/.."
cli=$(realpath "${1:-build/app/coopdyna-cli}")
seeds=${2:-1 2 3 4 5}
scale=${3:-50}
trials=${4:-10}
out=${5:-$(mktemp -d)}
mkdir -p "$out"
maze=resources/mazes/paper-two-robots.maze
for seed in $seeds; do
  for planning in fixed auto; do
    "$cli" run --rig sim --maze "$maze" --robots 2 --trials "$trials" --poses truth \
      --time-scale "$scale" --seed "$seed" --planning "$planning" --timing \
      --csv "$out/$planning-$seed.csv" >"$out/$planning-$seed.txt"
  done
done
python3 - "$maze" "$out" "$seeds" <<'PY'
import collections, csv, re, sys
maze_path, out, seeds = sys.argv[1], sys.argv[2], sys.argv[3].split()
rows = [l.rstrip("\n") for l in open(maze_path) if not l.startswith(";")]
rows = [r for r in rows if r]
free = lambda r, c: 0 <= r < len(rows) and 0 <= c < len(rows[0]) and rows[r][c] != "#"
def find(ch):
    return next((r, c) for r, row in enumerate(rows) for c, x in enumerate(row) if x == ch)
def bfs(a, b):
    dist, todo = {a: 0}, collections.deque([a])
    while todo:
        r, c = todo.popleft()
        for n in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
            if free(*n) and n not in dist:
                dist[n] = dist[(r, c)] + 1
                todo.append(n)
    return dist[b]
goal = find("G")
shortest = {1: bfs(find("S"), goal), 2: bfs(find("2"), goal)}
print(f"shortest paths: robot 1 {shortest[1]}, robot 2 {shortest[2]}")
def trials_to(path):
    legs = collections.defaultdict(list)
    for row in csv.DictReader(open(path)):
        legs[(int(row["robot"]), int(row["trial"]))].append(int(row["steps"]))
    trials = sorted({t for _, t in legs})
    ratio = [sum(sum(legs[(r, t)]) / len(legs[(r, t)]) for r in (1, 2)) /
             sum(shortest.values()) for t in trials]
    first = next((t for t, x in zip(trials, ratio) if x <= 1.2), None)
    settled = next((t for i, t in enumerate(trials) if all(x <= 1.2 for x in ratio[i:])), None)
    return first, settled, ratio
def timing(path):
    text = open(path).read()
    get = lambda name: re.search(name + r": median ([\d.]+) p99 ([\d.]+) max ([\d.]+) ms", text).groups()
    rates = re.findall(r"robot \d planning: (\d+) steps/s, per decision min (\d+) median (\d+)", text)
    copy = re.search(r"planning shadow copy: median [\d.]+ p99 [\d.]+ max ([\d.]+) ms", text)
    shadows = re.search(r"planning intervals: (\d+), swapped in (\d+), discarded (\d+) \((\d+) steps", text)
    shadow = f"copy max {copy.group(1)} ms, intervals {'/'.join(shadows.groups())}" if copy and shadows else "-"
    return get("decision due->issued"), get("decision work"), get("planning stop wait"), rates, shadow
print("seed planning first<=1.2x settled<=1.2x | due->issued ms (median p99 max) | work ms "
      "(median p99 max) | stop wait ms max | per robot: steps/s, min and median per decision | "
      "shadows: copy max, intervals started/swapped/discarded/discarded steps")
for seed in seeds:
    for planning in ("fixed", "auto"):
        first, settled, ratio = trials_to(f"{out}/{planning}-{seed}.csv")
        due, work, stop, rates, shadow = timing(f"{out}/{planning}-{seed}.txt")
        print(f"{seed} {planning} {first} {settled} | {' '.join(due)} | {' '.join(work)} | "
              f"{stop[2]} | " + "; ".join(" ".join(r) for r in rates) + f" | {shadow}" +
              " | ratios " + " ".join(f"{x:.2f}" for x in ratio))
PY
echo "study: outputs in $out"
