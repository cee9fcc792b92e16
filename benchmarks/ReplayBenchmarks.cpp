// Replay (docs/recording.md, docs/performance-replay.md): scrubbing to any moment of a one-hour,
// 16-robot session recorded on the simulated rig, and what recording costs the grid executor.
#include "experiment/Checkpoint.h"
#include "files/MazeFile.h"
#include "replay/RunRecording.h"
#include "replay/RunReplay.h"
#include "rig/RigRecording.h"
#include "rig/RigTrialSupervisor.h"
#include "rig/SimulatedRig.h"

#include <algorithm>
#include <benchmark/benchmark.h>
#include <chrono>
#include <cstdio>
#include <random>

using namespace coopdyna;

namespace {

Maze openArena() {
    const MazeLoad load = loadMazeFile(QStringLiteral(COOPDYNA_MAZE_DIR "/open-12x12.maze"));
    if (!load.maze) throw std::runtime_error(load.error);
    return *load.maze;
}

ExperimentConfig teamOf16() {
    ExperimentConfig c; // coopdyna-cli run's defaults: cooperative, K = 100, fixed planning
    c.mode = ExperimentMode::Cooperative;
    c.robots = 16;
    c.trials = 1000; // more than an hour holds
    c.params.planningSteps = 100;
    c.seed = 1;
    return c;
}

// One hour of rig time on the simulated rig (ground-truth poses), recorded as `run --record` does.
struct Session {
    Maze maze = openArena();
    ExperimentConfig config = teamOf16();
    std::string text;
    replay::RecordingIndex index;
};

const Session& oneHourSession() {
    static const Session session = [] {
        Session s;
        rig::RigTrialSupervisor supervisor(s.maze, s.config, ControllerParameters{}, 1);
        double now = 0;
        auto recording =
            rig::RigRecording::attach(supervisor, 1, "{}", nullptr, [&now] { return now; });
        rig::SimulatedRigSettings settings;
        settings.seed = s.config.seed;
        rig::SimulatedRig rig(s.maze, supervisor.homes(), settings);
        rig::runOnSimulatedRig(rig, supervisor, 0, 3600, [&](const rig::SimulatedRig& r) {
            now = r.time();
            recording->afterCycle(supervisor, [&r] {
                std::vector<std::optional<GroundPose>> poses;
                for (int i = 0; i < r.arena().robotCount(); ++i)
                    poses.emplace_back(r.arena().robot(i).pose());
                return poses;
            });
        });
        recording->atEnd(supervisor);
        s.text = std::string(replay::kRecordingMagic) + "\n" + recording->take();
        s.index = replay::indexRecording(s.text, "one-hour");
        return s;
    }();
    return session;
}

void sessionCounters(benchmark::State& state, const Session& s) {
    const replay::RunIndex& run = s.index.runs.front();
    state.counters["decisions"] = static_cast<double>(run.decisions.size());
    state.counters["checkpoints"] = static_cast<double>(run.checkpoints.size());
    state.counters["MB"] = static_cast<double>(s.text.size()) / 1e6;
    std::size_t poseBytes = 0, checkpointBytes = 0;
    for (const replay::RecordEntry& e : s.index.entries) {
        if (e.kind == 'q') poseBytes += e.text.size() + 1;
        if (e.kind == 'c') checkpointBytes += e.text.size() + e.block.size() + 2;
    }
    const double n = static_cast<double>(run.decisions.size());
    state.counters["B_per_decision"] = static_cast<double>(s.text.size()) / n;
    state.counters["B_per_decision_no_poses_no_ckpt"] =
        static_cast<double>(s.text.size() - poseBytes - checkpointBytes) / n;
}

} // namespace

// A scrub to a moment drawn at random (seeded): restore the nearest checkpoint, replay to it.
// max_ms: the slowest of the iterations.
static void BM_ScrubOneHour16Robots(benchmark::State& state) {
    const Session& s = oneHourSession();
    replay::RunReplay replay(s.index, 0, s.maze, s.config, "one-hour");
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<long> moment(0, replay.decisions());
    double slowest = 0;
    for (auto _ : state) {
        const auto began = std::chrono::steady_clock::now();
        const std::string d = replay.seek(moment(rng));
        slowest = std::max(slowest, std::chrono::duration<double, std::milli>(
                                        std::chrono::steady_clock::now() - began)
                                        .count());
        if (!d.empty()) state.SkipWithError(d.c_str());
        benchmark::DoNotOptimize(replay.executor().ticks());
    }
    state.counters["max_ms"] = slowest;
    sessionCounters(state, s);
}
BENCHMARK(BM_ScrubOneHour16Robots)->Unit(benchmark::kMillisecond)->Iterations(200);

// The worst moments: just before each checkpoint, taken from the end backwards (each one restores
// the checkpoint before and replays the whole interval).
static void BM_ScrubWorstCaseOneHour16Robots(benchmark::State& state) {
    const Session& s = oneHourSession();
    replay::RunReplay replay(s.index, 0, s.maze, s.config, "one-hour");
    std::vector<long> worst;
    const replay::RunIndex& run = s.index.runs.front();
    for (std::size_t c = 1; c < run.checkpoints.size(); ++c) {
        long k = 0; // decision records before checkpoint c
        for (std::size_t d : run.decisions)
            if (d < run.checkpoints[c]) ++k;
        worst.push_back(k - 1);
    }
    std::sort(worst.rbegin(), worst.rend());
    std::size_t i = 0;
    double slowest = 0;
    for (auto _ : state) {
        if (i == worst.size()) {
            state.PauseTiming();
            replay.seek(replay.decisions());
            i = 0;
            state.ResumeTiming();
        }
        const auto began = std::chrono::steady_clock::now();
        const std::string d = replay.seek(worst[i++]);
        slowest = std::max(slowest, std::chrono::duration<double, std::milli>(
                                        std::chrono::steady_clock::now() - began)
                                        .count());
        if (!d.empty()) state.SkipWithError(d.c_str());
        state.counters["replayed"] = static_cast<double>(replay.lastSeekReplayed());
    }
    state.counters["max_ms"] = slowest;
}
BENCHMARK(BM_ScrubWorstCaseOneHour16Robots)->Unit(benchmark::kMillisecond)->Iterations(40);

// The grid executor's ticks, 16 robots on the open arena, K = 100, with (1) and without (0) the
// recording (encoder, checkpoints by the policy: every 100 decisions within 5 % of the time).
static void BM_GridTicksRecorded(benchmark::State& state) {
    const Maze maze = openArena();
    ExperimentConfig config = teamOf16();
    const bool recorded = state.range(0) == 1;
    long ticks = 0;
    std::size_t bytes = 0;
    for (auto _ : state) {
        state.PauseTiming();
        GridExecutor ex(maze, config, 1);
        replay::RunRecording recording(1, false, "{}");
        if (recorded) ex.setObserver(&recording.observer());
        state.ResumeTiming();
        for (int t = 0; t < 2000 && !ex.finished(); ++t) {
            ex.tick();
            if (recorded) {
                recording.betweenDecisions(ex);
                if (recording.encoder().text().size() > 64 * 1024) bytes += recording.take().size();
            }
        }
        bytes += recording.take().size();
        ticks += ex.ticks();
    }
    state.counters["ticks_per_s"] =
        benchmark::Counter(static_cast<double>(ticks), benchmark::Counter::kIsRate);
    if (recorded) state.counters["B_per_decision"] = static_cast<double>(bytes) / ticks;
}
BENCHMARK(BM_GridTicksRecorded)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(5);

BENCHMARK_MAIN();
