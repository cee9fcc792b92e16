#!/usr/bin/env python3
"""The team in a changing world (issue 29, docs/study.md "The team in a changing world").

Sutton & Barto's blocking and shortcut mazes with 1, 2 and 4 robots in cooperative mode, with
sharing (loss 0) and without (loss 1: every message is lost, each robot learns alone). The world
changes after the same number of ticks for every team size (the book's 1000 of 3000 and 3000 of
6000 steps: `--change` counts the team's real steps, so STEP = ticks x robots), and each run lasts
the book's budget in ticks. Measured per run: how long after the change a robot first crosses the
wall through the new opening (the shortcut's (3,8), the new way round the block's (3,0)), that is,
a leg of the team uses the new way: in ticks (time: the robots move at once) and in the team's real
steps (all robots' steps added). A run in which no robot crosses counts as the rest of the budget
and is reported as not found. Also measured: the tick by which every robot of the team has crossed
there (the whole team uses the new way; a run in which one never does counts as the budget's end).

Usage: studies/changing-world-team.py [--cli build/app/coopdyna-cli] [--runs R] [--seed S]
       [--planner P] [--robots 1,2,4] [--out FILE.md]
Every run is seeded (run i of a configuration: coopdyna's runSeed(S, i)); the table is printed
(and written to --out).
"""

import argparse
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
MAZES = os.path.join(HERE, "..", "resources", "mazes")

EXPERIMENTS = {
    # name: (change tick, budget ticks, planning steps, kappa, the opening's cell)
    "blocking": (1000, 3000, 10, 1e-4, (3, 0)),
    "shortcut": (3000, 6000, 50, 1e-3, (3, 8)),
}


def crossings(trace_path, gap, robots):
    """Per run: (tick, team real steps) of the first crossing of the wall row through `gap`, and
    the tick by which every robot has crossed there, from the trace's rows
    (run,tick,robot,row,col,action,next_row,next_col,kind)."""
    first = {}
    everyone = {}
    crossed = {}  # run -> the robots that have crossed
    steps = {}
    came = {}  # (run, robot) -> the row the robot entered the gap from
    with open(trace_path) as f:
        next(f)
        for line in f:
            run, tick, robot, row, col, _, nrow, ncol, _ = line.rstrip("\n").split(",")
            run, tick, robot = int(run), int(tick), int(robot)
            steps[run] = steps.get(run, 0) + 1
            here, there = (int(row), int(col)), (int(nrow), int(ncol))
            if there == gap and here != gap:
                came[(run, robot)] = here[0]
            elif here == gap and there != gap:
                origin = came.pop((run, robot), None)
                if origin is not None and origin != there[0] and there[1] == gap[1]:
                    if run not in first:
                        first[run] = (tick, steps[run])
                    crossed.setdefault(run, set()).add(robot)
                    if len(crossed[run]) == robots and run not in everyone:
                        everyone[run] = tick
    return first, everyone


def measure(cli, name, robots, share, planner, runs, seed):
    change, budget, n, kappa, gap = EXPERIMENTS[name]
    before = os.path.join(MAZES, f"{name}-maze.maze")
    after = os.path.join(MAZES, f"{name}-maze-after.maze")
    with tempfile.TemporaryDirectory() as tmp:
        trace = os.path.join(tmp, "trace.csv")
        # The book's settings for the Q planners; Dyna-PI with the project's rules (its own alpha,
        # beta, discount and step cost).
        learning = (["--alpha", "1", "--gamma", "0.95", "--step-cost", "0", "--epsilon", "0.1",
                     "--kappa", str(kappa)] if planner.startswith("dyna-q") else [])
        args = [cli, "experiment", "--maze", before, "--mode", "cooperative",
                "--robots", str(robots), "--planner", planner, "--planning-steps", str(n)] + \
            learning + ["--change", f"{change * robots}:{after}",
                "--step-budget", str(budget * robots), "--loss", "0" if share else "1",
                "--runs", str(runs), "--seed", str(seed), "--trace", trace]
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
        first, everyone = crossings(trace, gap, robots)
    ticks, team, all_ticks = [], [], []
    found = 0
    for run in range(1, runs + 1):
        if run in first:
            tick, steps = first[run]
            found += 1
        else:  # not within the budget: the rest of it
            tick, steps = budget, budget * robots
        ticks.append(max(0, tick - change))
        team.append(max(0, steps - change * robots))
        all_ticks.append(everyone.get(run, budget) - change)
    return (found, sum(ticks) / runs, sum(team) / runs, sorted(ticks)[runs // 2],
            sum(1 for r in range(1, runs + 1) if r in everyone), sum(all_ticks) / runs)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cli", default=os.path.join(HERE, "..", "build", "app", "coopdyna-cli"))
    parser.add_argument("--runs", type=int, default=20)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--planner", default="dyna-q-plus")
    parser.add_argument("--robots", default="1,2,4")
    parser.add_argument("--out", default="")
    args = parser.parse_args()
    lines = [f"planner {args.planner}, {args.runs} runs per row from seed {args.seed} "
             "(studies/changing-world-team.py)", "",
             "| maze | robots | sharing | found in | first crossing: ticks after the change "
             "(mean / median) | first crossing: team real steps after the change (mean) "
             "| every robot crossed: runs | every robot crossed: ticks after the change (mean) |",
             "|---|---|---|---|---|---|---|---|"]
    for name in EXPERIMENTS:
        for robots in [int(r) for r in args.robots.split(",")]:
            for share in ([True] if robots == 1 else [True, False]):
                found, ticks, team, median, all_found, all_ticks = measure(
                    args.cli, name, robots, share, args.planner, args.runs, args.seed)
                lines.append(f"| {name} | {robots} | {'on' if share else 'off'} | "
                             f"{found}/{args.runs} | {ticks:.0f} / {median} | {team:.0f} | "
                             f"{all_found}/{args.runs} | {all_ticks:.0f} |")
                print(lines[-1], flush=True)
    text = "\n".join(lines) + "\n"
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write("\n" + text)


if __name__ == "__main__":
    main()
