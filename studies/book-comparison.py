#!/usr/bin/env python3
"""coopdyna's Dyna-Q and Dyna-Q+ against the book's reference (issue 29, docs/study.md "Worlds that
change"): the mean cumulative reward at 1/3, 2/3 and the end of Sutton & Barto's blocking and
shortcut experiments, coopdyna's engine (`coopdyna-cli experiment --reward-csv`, both q-models)
beside studies/book-dyna-reference.py's textbook implementation, with the standard errors and the
relative differences; the target is within 15 %.

Usage: studies/book-comparison.py [--cli build/app/coopdyna-cli] [--runs R] [--seed S]
coopdyna's runs are its runs 1..R from seed S (runSeed); the reference's use seeds S..S+R-1.
"""

import argparse
import importlib.util
import math
import os
import subprocess
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
MAZES = os.path.join(HERE, "..", "resources", "mazes")

spec = importlib.util.spec_from_file_location("book", os.path.join(HERE, "book-dyna-reference.py"))
book = importlib.util.module_from_spec(spec)
spec.loader.exec_module(book)


def summary(values):
    mean = sum(values) / len(values)
    var = sum((v - mean) ** 2 for v in values) / max(1, len(values) - 1)
    return mean, math.sqrt(var / len(values))


def engine(cli, maze, method, model, runs, seed, points):
    _, _, change, budget, n, kappa = book.MAZES[maze]
    with tempfile.TemporaryDirectory() as tmp:
        reward = os.path.join(tmp, "reward.csv")
        subprocess.run([cli, "experiment", "--maze", os.path.join(MAZES, f"{maze}-maze.maze"),
                        "--mode", "dyna", "--planner", method, "--planning-steps", str(n),
                        "--alpha", "1", "--gamma", "0.95", "--step-cost", "0", "--epsilon", "0.1",
                        "--kappa", str(kappa), "--q-model", model, "--step-budget", str(budget),
                        "--change", f"{change}:{os.path.join(MAZES, maze + '-maze-after.maze')}",
                        "--runs", str(runs), "--seed", str(seed), "--reward-csv", reward],
                       check=True, stdout=subprocess.DEVNULL)
        steps = {r: [] for r in range(1, runs + 1)}
        with open(reward) as f:
            next(f)
            for line in f:
                cells = line.split(",")
                steps[int(cells[0])].append(int(cells[1]))
    return {p: summary([sum(1 for s in steps[r] if s <= p) for r in steps]) for p in points}


def reference(maze, plus, runs, seed, points):
    values = {p: [] for p in points}
    for i in range(runs):
        arrivals = book.run(maze, plus, seed + i)
        for p in points:
            values[p].append(sum(1 for a in arrivals if a <= p))
    return {p: summary(v) for p, v in values.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cli", default=os.path.join(HERE, "..", "build", "app", "coopdyna-cli"))
    parser.add_argument("--runs", type=int, default=50)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    print(f"{args.runs} runs each; coopdyna runs 1..{args.runs} of seed {args.seed}, the "
          f"reference seeds {args.seed}..{args.seed + args.runs - 1}\n")
    print("| maze | method | step | book reference | coopdyna, q-model map | difference "
          "| coopdyna, q-model tried | difference |")
    print("|---|---|---|---|---|---|---|---|")
    for maze, (_, _, _, budget, _, _) in book.MAZES.items():
        points = [budget // 3, 2 * budget // 3, budget]
        for method, plus in (("dyna-q", False), ("dyna-q-plus", True)):
            ref = reference(maze, plus, args.runs, args.seed, points)
            ours = {m: engine(args.cli, maze, method, m, args.runs, args.seed, points)
                    for m in ("map", "tried")}
            for p in points:
                cells = [f"{ref[p][0]:.1f} ± {ref[p][1]:.1f}"]
                for m in ("map", "tried"):
                    mean, err = ours[m][p]
                    cells += [f"{mean:.1f} ± {err:.1f}", f"{100 * (mean / ref[p][0] - 1):+.1f} %"]
                print(f"| {maze} | {method} | {p} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
