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
# An auto run is not reproducible (how much a step gets depends on the machine), so each seed's
# auto run is repeated REPEATS times (fixed K is deterministic: run once) and the mean is printed.
# Usage: scripts/study-planning-auto.sh [COOPDYNA_CLI] [SEEDS] [TIME_SCALE] [TRIALS] [OUT_DIR]
#        [REPEATS] (defaults: build/app/coopdyna-cli, "1 2 3 4 5", 50, 10, a temporary directory, 1)
set -euo pipefail
cd "$(dirname "$0")/.."
cli=$(realpath "${1:-build/app/coopdyna-cli}")
seeds=${2:-1 2 3 4 5}
scale=${3:-50}
trials=${4:-10}
out=${5:-$(mktemp -d)}
repeats=${6:-1}
mkdir -p "$out"
maze=resources/mazes/paper-two-robots.maze
for seed in $seeds; do
  for planning in fixed $(for i in $(seq 1 "$repeats"); do echo "auto$i"; done); do
    "$cli" run --rig sim --maze "$maze" --robots 2 --trials "$trials" --poses truth \
      --time-scale "$scale" --seed "$seed" --planning "${planning%%[0-9]*}" --timing \
      --csv "$out/$planning-$seed.csv" >"$out/$planning-$seed.txt"
  done
done
python3 - "$maze" "$out" "$seeds" "$repeats" <<'PY'
import collections, csv, re, sys
maze_path, out, seeds, repeats = sys.argv[1], sys.argv[2], sys.argv[3].split(), int(sys.argv[4])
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
    rates = re.findall(r"robot \d planning: (\d+) steps/s, per (?:real step|decision) min (\d+) median "
                       r"(\d+)(?: max \d+, of which after the learning median (\d+) max (\d+))?", text)
    copy = re.search(r"planning shadow copy: median [\d.]+ p99 [\d.]+ max ([\d.]+) ms", text)
    shadows = re.search(r"planning intervals: (\d+), swapped in (\d+), discarded (\d+) \((\d+) steps", text)
    shadow = f"copy max {copy.group(1)} ms, intervals {'/'.join(shadows.groups())}" if copy and shadows else "-"
    return get("decision due->issued"), get("decision work"), get("planning stop wait"), rates, shadow
print("seed planning first<=1.2x settled<=1.2x | due->issued ms (median p99 max) | work ms "
      "(median p99 max) | stop wait ms max | per robot: steps/s, min and median per real step, median "
      "and max after the learning | "
      "shadows: copy max, intervals started/swapped/discarded/discarded steps")
firsts = collections.defaultdict(list)
for seed in seeds:
    for planning in ["fixed"] + [f"auto{i}" for i in range(1, repeats + 1)]:
        first, settled, ratio = trials_to(f"{out}/{planning}-{seed}.csv")
        firsts[(seed, planning.rstrip("0123456789"))].append(first if first else len(ratio) + 1)
        due, work, stop, rates, shadow = timing(f"{out}/{planning}-{seed}.txt")
        print(f"{seed} {planning} {first} {settled} | {' '.join(due)} | {' '.join(work)} | "
              f"{stop[2]} | " + "; ".join(" ".join(r) for r in rates) + f" | {shadow}" +
              " | ratios " + " ".join(f"{x:.2f}" for x in ratio))
print("first trial <= 1.2x per seed (a run that never reached it counts as TRIALS + 1): "
      "fixed K | auto runs, mean")
for seed in seeds:
    auto = firsts[(seed, "auto")]
    print(f"seed {seed}: {firsts[(seed, 'fixed')][0]} | {' '.join(map(str, auto))}, "
          f"mean {sum(auto) / len(auto):.2f}")
fixed = [firsts[(s, "fixed")][0] for s in seeds]
auto = [sum(firsts[(s, "auto")]) / repeats for s in seeds]
print(f"all seeds: fixed K mean {sum(fixed) / len(fixed):.3f}, auto mean {sum(auto) / len(auto):.3f}; "
      f"auto fewer on {sum(a < f for a, f in zip(auto, fixed))}, equal on "
      f"{sum(a == f for a, f in zip(auto, fixed))}, more on {sum(a > f for a, f in zip(auto, fixed))} seeds")
PY
echo "study: outputs in $out"
