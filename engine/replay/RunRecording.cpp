#include "replay/RunRecording.h"

#include "experiment/Checkpoint.h"

namespace coopdyna::replay {

RunRecording::RunRecording(int run, bool rig, const std::string& configJson,
                           CheckpointPolicy policy, std::function<double()> clock)
    : encoder_(std::move(clock)), policy_(policy), lastAt_(std::chrono::steady_clock::now()) {
    encoder_.runBegins(run, rig);
    encoder_.text().pop_back(); // the run line goes on with the settings
    encoder_.text() += ' ';
    encoder_.text() += configJson;
    encoder_.text() += '\n';
}

void RunRecording::restored(const GridExecutor& executor, const std::string& checkpoint) {
    encoder_.checkpoint('r', executor.ticks(), checkpoint);
    lastTick_ = executor.ticks();
    lastPlanned_ = encoder_.plannedSteps();
    lastAt_ = std::chrono::steady_clock::now();
}

void RunRecording::checkpointNow(const GridExecutor& executor) {
    if (executor.ticks() == lastTick_) return; // this state is recorded already
    const auto began = std::chrono::steady_clock::now();
    encoder_.checkpoint('c', executor.ticks(), writeCheckpoint(executor));
    const auto ended = std::chrono::steady_clock::now();
    lastCost_ = std::chrono::duration<double>(ended - began).count();
    checkpointSeconds_ += lastCost_;
    ++checkpoints_;
    lastTick_ = executor.ticks();
    lastPlanned_ = encoder_.plannedSteps();
    lastAt_ = ended;
}

bool RunRecording::betweenDecisions(const GridExecutor& executor) {
    const long since = executor.ticks() - std::max(0L, lastTick_);
    if (since <= 0) return false;
    const bool due = since >= policy_.everyDecisions ||
                     encoder_.plannedSteps() - lastPlanned_ >= policy_.everyPlannedSteps;
    if (!due) return false;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - lastAt_).count();
    if (seconds < policy_.timeRatio * lastCost_) return false;
    checkpointNow(executor);
    return true;
}

} // namespace coopdyna::replay
