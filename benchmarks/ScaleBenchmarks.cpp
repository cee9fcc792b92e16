// Scale of the grid executor (issue 8): 16 robots with K = 100 on a 300x300 random maze, ticks per
// second, and the learner's memory per state per robot (target: at most 64 bytes).
#include "experiment/GridExecutor.h"
#include "grid/MazeGenerator.h"

#include <benchmark/benchmark.h>
#include <malloc.h>

using namespace coopdyna;

namespace {

constexpr int kSide = 300;
constexpr int kRobots = 16;

Maze scaleMaze() {
    MazeGeneratorSettings s;
    s.kind = MazeKind::Random;
    s.rows = kSide;
    s.cols = kSide;
    s.density = 0.2;
    s.robots = kRobots;
    s.seed = 1;
    return generateMaze(s);
}

ExperimentConfig scaleConfig() {
    ExperimentConfig c;
    c.mode = ExperimentMode::Cooperative;
    c.robots = kRobots;
    c.trials = 1000; // never ends within the benchmark
    c.params.planningSteps = 100;
    c.params.gamma = 0.99; // a long horizon for long paths (docs/planners.md)
    c.maxSteps = 1000000000;
    return c;
}

// Bytes one learner holds per state: every per-cell table of DynaAgent. Vectors the agent exposes
// count with their capacity; the private ones are built at their final size, so size is capacity:
// policy w and its Boltzmann weights e^w (2 x 4 floats), the dense neighbour table each agent
// builds (4 ints), its dead-end flags (1 byte, counted always: the worst case), and the per-cell
// decision counts of the revisit rule (uint32 leg + uint16 count).
double learnerBytesPerState(const DynaAgent& agent, int teamSize) {
    const double cells = agent.model().shape().cellCount();
    double bytes = 0;
    bytes += 2 * cells * sizeof(std::array<float, kActionCount>);       // w, e^w
    bytes += agent.evaluation(Leg::Forward).capacity() * sizeof(float); // V forward
    bytes += agent.evaluation(Leg::Back).capacity() * sizeof(float);    // V back
    bytes += cells * sizeof(CellKnowledge);                             // map
    bytes += agent.model().knownFree().capacity() * sizeof(int);        // known-free list
    bytes += cells * (sizeof(std::uint32_t) + sizeof(std::uint16_t));   // decision counts
    bytes += cells * sizeof(std::array<int, kActionCount>) / teamSize;  // neighbour table, shared
    bytes += cells * sizeof(char); // dead-end flags of the transformation, once the goal is known
    // Values waiting for the turn at home, one map node per entry (about 48 bytes with the node).
    bytes += agent.pendingValues().size() * (sizeof(DynaAgent::PendingAverages::value_type) + 32);
    return bytes / cells;
}

// Heap bytes in use (glibc), to check the count above against what the allocator hands out.
double heapBytes() {
    const struct mallinfo2 m = mallinfo2();
    return static_cast<double>(m.uordblks + m.hblkhd);
}

} // namespace

// Ticks per second: one tick is one real step and K = 100 hypothetical steps for each of 16 robots.
static void BM_GridExecutor300x300Robots16K100(benchmark::State& state) {
    const Maze maze = scaleMaze();
    const ExperimentConfig config = scaleConfig();
    const double before = heapBytes();
    GridExecutor executor(maze, config, 1);
    const double constructed = heapBytes() - before;
    for (int i = 0; i < state.range(0); ++i)
        executor.tick(); // past the first, emptiest steps
    const int batch = 50;
    for (auto _ : state)
        for (int i = 0; i < batch; ++i)
            executor.tick();
    const double cells = maze.shape().cellCount();
    double worst = 0;
    for (const RobotRun& r : executor.robots())
        worst = std::max(worst, learnerBytesPerState(r.agent, kRobots));
    // The worst case: a robot that knows every free cell (its known-free list at full length).
    DynaAgent explored = executor.robots().front().agent;
    for (int i = 0; i < maze.shape().cellCount(); ++i)
        if (maze.isFree(maze.shape().cellAt(i)))
            explored.mutableModel().markFree(maze.shape().cellAt(i));
    state.SetItemsProcessed(state.iterations() * batch);
    state.counters["ticks_per_second"] = benchmark::Counter(
        static_cast<double>(state.iterations()) * batch, benchmark::Counter::kIsRate);
    state.counters["learner_bytes_per_state"] =
        worst; // the largest of the 16 robots, after the run
    state.counters["learner_bytes_per_state_all_known"] = learnerBytesPerState(explored, kRobots);
    state.counters["heap_bytes_per_state_per_robot_at_start"] = constructed / (cells * kRobots);
    state.counters["ticks_total"] = static_cast<double>(executor.ticks());
}
BENCHMARK(BM_GridExecutor300x300Robots16K100)->Arg(0)->Arg(2000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
