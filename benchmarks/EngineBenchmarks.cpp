// Speed of the learning core: hypothetical Dyna-PI steps per second (docs/performance.md).
#include "learning/DynaAgent.h"

#include <benchmark/benchmark.h>

using namespace coopdyna;

// K hypothetical steps on a 100x100 maze the robot has fully explored, with the goal known.
static void BM_DynaPiPlanningSteps(benchmark::State& state) {
    const GridShape shape(100, 100);
    DynaAgent agent(shape, {0, 0}, DynaParameters{}, true);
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
BENCHMARK(BM_DynaPiPlanningSteps)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
