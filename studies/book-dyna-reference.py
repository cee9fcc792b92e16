#!/usr/bin/env python3
"""The book's reference for issue 29: textbook tabular Dyna-Q and Dyna-Q+ on Sutton & Barto's
blocking and shortcut mazes (2nd ed., section 8.3, Examples 8.2 and 8.3), written from the book's
pseudo-code (section 8.2, "Tabular Dyna-Q") and nothing of coopdyna's, so that coopdyna's engine
can be compared with it (docs/study.md, "Worlds that change").

The book's setting: a 6x9 grid, start (5,3), goal (0,8) (row 0 at the top), actions up, down,
left, right; a move into a wall or off the grid leaves the agent where it is; reward 1 on
entering the goal, 0 otherwise; the goal ends the episode and the agent starts again at the start;
epsilon-greedy 0.1 (ties broken at random), alpha 1, gamma 0.95. Blocking maze: the wall in row 3
spans columns 0..7 (the way round its right end), after 1000 of 3000 steps columns 1..8; n = 10,
kappa 1e-4. Shortcut maze: columns 1..8, after 3000 of 6000 steps columns 1..7 (a shortcut at the
right end); n = 50, kappa 1e-3.

Dyna-Q (the book's pseudo-code): Q(S,A) += alpha [R + gamma max_a Q(S',a) - Q(S,A)] for the real
step; Model(S,A) <- R, S'; then n times: S a random previously observed state, A a random action
previously taken in S, R, S' <- Model(S,A), the same update. Dyna-Q+: the planning reward is
R + kappa sqrt(tau), tau the real steps since (S,A) was last tried, and (footnote) every action of
an observed state is considered in planning, an untried one leading back to S with reward 0.

The world changes at the first step at or after the change step at which the agent does not stand
on a cell the change makes an obstacle (coopdyna's rule; in the blocking maze the agent may stand
on (3,8) then).

Usage: studies/book-dyna-reference.py [--runs R] [--seed S] [--curves DIR]
Prints, for each maze and method, the mean cumulative reward over the runs at 1/3, 2/3 and the
end of the budget (+- its standard error); --curves DIR writes DIR/book-MAZE-METHOD.csv (step, mean cumulative reward).
"""

import argparse
import math
import os
import random

ROWS, COLS = 6, 9
START, GOAL = (5, 3), (0, 8)
ACTIONS = [(-1, 0), (1, 0), (0, -1), (0, 1)]  # up, down, left, right

MAZES = {
    # name: (wall before, wall after, change step, budget, n, kappa)
    "blocking": ([(3, c) for c in range(0, 8)], [(3, c) for c in range(1, 9)], 1000, 3000, 10, 1e-4),
    "shortcut": ([(3, c) for c in range(1, 9)], [(3, c) for c in range(1, 8)], 3000, 6000, 50, 1e-3),
}
EPSILON, ALPHA, GAMMA = 0.1, 1.0, 0.95


def step(walls, s, a):
    r, c = s[0] + ACTIONS[a][0], s[1] + ACTIONS[a][1]
    if r < 0 or r >= ROWS or c < 0 or c >= COLS or (r, c) in walls:
        return s, 0.0
    return (r, c), (1.0 if (r, c) == GOAL else 0.0)


def greedy(q, s, rng):
    values = q[s]
    best = max(values)
    return rng.choice([a for a in range(4) if values[a] == best])


def run(maze, plus, seed):
    before, after, change, budget, n, kappa = MAZES[maze]
    rng = random.Random(seed)
    walls = set(before)
    q = {(r, c): [0.0] * 4 for r in range(ROWS) for c in range(COLS)}
    model = {}  # (s, a) -> (r, s')
    last = {}  # (s, a) -> the real step it was last tried at
    observed = []  # states in the order first observed (a list: random.choice is seeded)
    seen = set()
    s = START
    changed = False
    arrivals = []  # the steps at which the goal was entered
    for t in range(budget):
        if not changed and t >= change and s not in after:
            walls, changed = set(after), True
        a = rng.randrange(4) if rng.random() < EPSILON else greedy(q, s, rng)
        s2, reward = step(walls, s, a)
        target = 0.0 if s2 == GOAL else max(q[s2])
        q[s][a] += ALPHA * (reward + GAMMA * target - q[s][a])
        model[(s, a)] = (reward, s2)
        last[(s, a)] = t
        if s not in seen:
            seen.add(s)
            observed.append(s)
        for _ in range(n):
            ps = rng.choice(observed)
            if plus:
                pa = rng.randrange(4)
                pr, ps2 = model.get((ps, pa), (0.0, ps))  # untried: back to ps, reward 0
                pr += kappa * math.sqrt(t + 1 - last.get((ps, pa), 0))
            else:
                pa = rng.choice([b for b in range(4) if (ps, b) in model])
                pr, ps2 = model[(ps, pa)]
            ptarget = 0.0 if ps2 == GOAL else max(q[ps2])
            q[ps][pa] += ALPHA * (pr + GAMMA * ptarget - q[ps][pa])
        if s2 == GOAL:
            arrivals.append(t + 1)
            s = START
        else:
            s = s2
    return arrivals


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=50)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--curves", default="")
    args = parser.parse_args()
    print(f"book reference: {args.runs} runs each, seeds {args.seed}..{args.seed + args.runs - 1}")
    for maze, (_, _, change, budget, n, kappa) in MAZES.items():
        for plus in (False, True):
            method = "dyna-q-plus" if plus else "dyna-q"
            curve = [0.0] * (budget + 1)
            points = [budget // 3, 2 * budget // 3, budget]
            at = {p: [] for p in points}  # each run's cumulative reward there
            for i in range(args.runs):
                arrivals = run(maze, plus, args.seed + i)
                k = 0
                for t in range(budget + 1):
                    while k < len(arrivals) and arrivals[k] <= t:
                        k += 1
                    curve[t] += k / args.runs
                    if t in at:
                        at[t].append(k)

            def stderr(values):
                mean = sum(values) / len(values)
                var = sum((v - mean) ** 2 for v in values) / max(1, len(values) - 1)
                return math.sqrt(var / len(values))

            print(f"{maze} {method} n={n} kappa={kappa if plus else 0}: " +
                  " ".join(f"{p}: {curve[p]:.2f} +- {stderr(at[p]):.2f}" for p in points))
            if args.curves:
                os.makedirs(args.curves, exist_ok=True)
                with open(os.path.join(args.curves, f"book-{maze}-{method}.csv"), "w") as f:
                    f.write("step,cumulative_reward\n")
                    for t in range(0, budget + 1, 10):
                        f.write(f"{t},{curve[t]:.4f}\n")


if __name__ == "__main__":
    main()
