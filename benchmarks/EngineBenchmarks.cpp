// Speed of the learning core: hypothetical Dyna-PI steps per second (docs/performance.md), the
// size and time of a start-of-run checkpoint, and the rig's planning shadow (copy and swap).
#include "experiment/Checkpoint.h"
#include "experiment/GridExecutor.h"
#include "grid/MazeFormat.h"
#include "grid/MazeGenerator.h"
#include "learning/DynaAgent.h"
#include "planners/PlannerRegistry.h"
#include "planners/PrioritizedPlanner.h"

#include <benchmark/benchmark.h>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

using namespace coopdyna;

// A random square maze of `side` cells a side (maze generate --kind random) with room for `robots`.
static Maze randomMaze(int side, double density, std::uint64_t seed, int robots = 1) {
    MazeGeneratorSettings s;
    s.kind = MazeKind::Random;
    s.rows = side;
    s.cols = side;
    s.density = density;
    s.robots = robots;
    s.seed = seed;
    return generateMaze(s);
}

// K hypothetical steps on a 100x100 maze the robot has fully explored, with the goal known.
// Argument 0: the project's rules (|w| <= 8, step cost 0.01: every row on eq. (1)'s cached fast
// path); 1: the paper's (no bound, no step cost: rows wider than the fast spread take the exact
// draw). docs/performance.md.
static void BM_DynaPiPlanningSteps(benchmark::State& state) {
    const GridShape shape(100, 100);
    DynaParameters params;
    if (state.range(0) == 1) {
        params.policyLimit = std::numeric_limits<double>::infinity();
        params.stepCost = 0;
        params.revisitScale = 0;
        params.keepDeadEnds = false;
    }
    state.SetLabel(state.range(0) == 1 ? "rules paper" : "rules project");
    DynaAgent agent(shape, {0, 0}, params, true);
    Random maze(9);
    for (int i = 0; i < shape.cellCount(); ++i) {
        const Cell c = shape.cellAt(i);
        if (maze.uniform() < 0.2 && !(c == Cell{0, 0}) && !(c == Cell{99, 99}))
            agent.mutableModel().markObstacle(c);
        else
            agent.mutableModel().markFree(c);
    }
    agent.receiveGoal({99, 99});
    Random rng(1);
    const int batch = 10000;
    for (auto _ : state)
        agent.plan(rng, batch);
    state.SetItemsProcessed(state.iterations() * batch);
    state.counters["steps_per_second"] = benchmark::Counter(
        static_cast<double>(state.iterations()) * batch, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DynaPiPlanningSteps)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// CPU per real step of a whole learning run (planning included): one symmetric robot, K = 100,
// 10 trials on a random 32x32 maze (density 0.1, seed 101), the defaults (gamma auto). Argument:
// 0 dyna-pi, 2 prioritized. The issue-14 target: prioritized at most 2x dyna-pi per real step.
static void BM_CpuPerRealStep(benchmark::State& state) {
    const Maze maze = randomMaze(32, 0.1, 101);
    ExperimentConfig c;
    c.mode = ExperimentMode::Symmetric;
    c.robots = 1;
    c.trials = 10;
    c.params.planner = registeredPlanners()[static_cast<std::size_t>(state.range(0))].name;
    c.params.autoGamma = true;
    // Second argument: prioritized's policy rule, 0 values (the default), 1 td (docs/planners.md).
    c.params.plannerOptions.set("sweep-policy", state.range(1) ? "td" : "values");
    long steps = 0;
    int run = 0;
    for (auto _ : state) {
        GridExecutor ex(maze, c, ++run);
        ex.onLegEnded = [&](const LegRecord& l) { steps += l.steps; };
        ex.runToEnd();
    }
    state.counters["real_steps"] =
        benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
    state.counters["us_per_real_step"] =
        benchmark::Counter(static_cast<double>(steps) * 1e-6,
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_CpuPerRealStep)
    ->Args({0, 0})
    ->Args({2, 0})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

// The checkpoint text of a run's fresh team (experiment/Checkpoint.h): 16 robots on a random 64x64
// maze. The rig session wrote it on the UI thread at every start before RunLedger made it on the
// recorder thread (docs/architecture.md); the text's size is reported as `bytes`.
static void BM_StartCheckpointOfSixteenRobotsOn64x64(benchmark::State& state) {
    const Maze maze = randomMaze(64, 0.2, 1, 16);
    ExperimentConfig c;
    c.mode = ExperimentMode::Cooperative;
    c.robots = 16;
    const GridExecutor fresh(maze, c, 1);
    const std::size_t bytes = writeCheckpoint(fresh).size();
    state.SetLabel(state.range(0) == 0 ? "text" : "team");
    for (auto _ : state) {
        if (state.range(0) == 0) { // the text (what moved off the UI thread)
            const std::string text = writeCheckpoint(fresh);
            benchmark::DoNotOptimize(text.data());
        } else { // building the team (the rig's supervisor still does, on the UI thread)
            GridExecutor team(maze, c, 1);
            benchmark::DoNotOptimize(&team);
        }
    }
    state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_StartCheckpointOfSixteenRobotsOn64x64)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The rig's planning shadow (`--planning auto`, docs/planners.md, "The shadow"): what the start
// of a planning interval costs the supervisor's thread (copying a robot's learner into its
// shadow, whose buffers are reused) and what the decision's swap costs (GridExecutor::
// exchangeAgent). First argument, the map: 0 the paper's two-robot arena (robot 1 of 2
// cooperative robots after 300 ticks), 1 a random 64x64 maze (density 0.2, seed 1, one symmetric
// robot after 3,000 ticks), 2 the same at 128x128. Second: 0 copy, 1 swap. Third: the planner
// (0 dyna-pi, 2 prioritized: its sweep queue is copied too). K = 100, fixed, to walk the robot.
static void BM_PlanningShadow(benchmark::State& state) {
    Maze maze;
    ExperimentConfig c;
    c.params.planningSteps = 100;
    c.params.planner = registeredPlanners()[static_cast<std::size_t>(state.range(2))].name;
    int ticks = 3000;
    if (state.range(0) == 0) {
        std::ifstream in(COOPDYNA_MAZE_DIR "/paper-two-robots.maze");
        std::stringstream text;
        text << in.rdbuf();
        maze = parseMaze(text.str(), "paper-two-robots.maze");
        c.mode = ExperimentMode::Cooperative;
        c.robots = 2;
        ticks = 300;
    } else {
        maze = randomMaze(state.range(0) == 1 ? 64 : 128, 0.2, 1);
        c.mode = ExperimentMode::Symmetric;
        c.robots = 1;
    }
    c.trials = 1000; // the walk never ends the run
    GridExecutor team(maze, c, 1);
    for (int t = 0; t < ticks && !team.finished(); ++t)
        team.tick();
    DynaAgent shadow = team.robots()[0].agent;
    const bool swap = state.range(1) == 1;
    state.SetLabel(std::string(state.range(0) == 0   ? "paper arena"
                               : state.range(0) == 1 ? "64x64"
                                                     : "128x128") +
                   (swap ? " swap " : " copy ") + c.params.planner);
    for (auto _ : state) {
        if (swap)
            team.exchangeAgent(0, shadow);
        else
            shadow = team.robots()[0].agent;
        benchmark::DoNotOptimize(&shadow);
    }
    const DynaAgent& a = team.robots()[0].agent;
    const std::size_t cells = static_cast<std::size_t>(maze.rows() * maze.cols());
    // What a copy moves: the policy and its weights, two evaluations, the map, the decision
    // counts, the queue (prioritized) and the caches, in bytes (approximately).
    state.counters["bytes"] = static_cast<double>(
        cells * (2 * 4 * sizeof(float) + 2 * sizeof(float) + 1 + 4 + 2) +
        a.model().knownFree().size() * sizeof(int) +
        (dynamic_cast<const PrioritizedPlanner*>(&a.planner()) ? cells * (2 * 4 + 4) : 0));
}
BENCHMARK(BM_PlanningShadow)
    ->Args({0, 0, 0})
    ->Args({0, 1, 0})
    ->Args({0, 0, 2})
    ->Args({1, 0, 0})
    ->Args({1, 0, 2})
    ->Args({1, 1, 0})
    ->Args({2, 0, 0})
    ->Args({2, 0, 2})
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
