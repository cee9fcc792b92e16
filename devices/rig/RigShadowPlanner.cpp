#include "rig/RigShadowPlanner.h"

#include "replay/TeamReplay.h"
#include "rig/PlanningThread.h"

#include <algorithm>

namespace coopdyna::rig {

namespace {
using Clock = std::chrono::steady_clock;
} // namespace

// A recording replays the thread's slices (replay/TeamReplay.h).
static_assert(PlanningThread::kSliceSteps == replay::kShadowSliceSteps);

// Each shadow starts as a copy of its robot's learner (same grid, same parameters: the buffers
// every later copy reuses) and plans with its own random stream.
RigShadowPlanner::RigShadowPlanner(GridExecutor& team, const ExperimentConfig& config, int run,
                                   DecisionTiming& timing)
    : team_(team), timing_(timing) {
    const std::uint64_t seed = runSeed(config.seed, run);
    const std::size_t n = static_cast<std::size_t>(config.robots);
    for (std::size_t r = 0; r < n; ++r)
        shadows_.push_back(
            {team_.robots()[r].agent, Random(mixSeed(seed, 300 + static_cast<std::uint64_t>(r)))});
    open_.assign(n, 0);
    for (const Shadow& shadow : shadows_)
        streamsAtStart_.push_back(shadow.rng);
    budget_.assign(n, 0);
    plannedSinceDue_.assign(n, 0);
    thread_ = std::make_unique<PlanningThread>(
        config.robots, [this](int r, const std::atomic<bool>& stop, long max) {
            if (gate_) gate_(r);
            Shadow& shadow = shadows_[static_cast<std::size_t>(r)];
            return shadow.agent.planUntil(shadow.rng, stop, 0, max);
        });
}

RigShadowPlanner::~RigShadowPlanner() = default;

// While an interval runs the thread draws from the shadows' streams: theirs as it began.
std::vector<std::string> RigShadowPlanner::streams() const {
    std::vector<std::string> states;
    for (std::size_t r = 0; r < shadows_.size(); ++r)
        states.push_back(intervalOpen_ ? streamsAtStart_[r].state() : shadows_[r].rng.state());
    return states;
}

// A new interval once the last one is over and the thread has parked (at once after a swap; after
// a discard, when the thread next runs and sees its stop flag): the live agents are copied to the
// shadows here, on the caller's thread, and do not change until the interval ends (a cycle in the
// middle of the drives writes no agent; the decision reads them). Each robot may plan what the
// cap leaves it besides the K after the learning.
void RigShadowPlanner::resume() {
    if (intervalOpen_ || team_.finished() || !thread_->parked()) return;
    if (lastDiscarded_) { // the thread has parked: its counts of the discarded interval are final
        std::vector<long> discarded(open_.size(), 0);
        for (std::size_t r = 0; r < open_.size(); ++r)
            if (open_[r]) discarded[r] = thread_->planned(static_cast<int>(r));
        for (long n : discarded)
            timing_.discardedSteps += n;
        lastDiscarded_ = false;
        if (team_.observer()) team_.observer()->discardedPlanned(discarded);
    }
    const long cap = team_.config().planningCap;
    const long k = team_.config().params.planningSteps;
    bool any = false;
    for (std::size_t r = 0; r < shadows_.size(); ++r) {
        budget_[r] = team_.robots()[r].finished ? 0 : std::max(0L, cap - k - plannedSinceDue_[r]);
        open_[r] = budget_[r] > 0;
        any = any || open_[r];
    }
    if (!any) return; // every robot has its cap until the next decision is due
    const auto began = Clock::now();
    for (std::size_t r = 0; r < shadows_.size(); ++r)
        if (open_[r]) shadows_[r].agent = team_.robots()[r].agent; // reuses the shadow's buffers
    timing_.copy.push_back(std::chrono::duration<double>(Clock::now() - began).count());
    for (std::size_t r = 0; r < shadows_.size(); ++r)
        streamsAtStart_[r] = shadows_[r].rng; // a copy of 2.5 kB each, for a recording
    thread_->start(budget_);
    intervalOpen_ = true;
    if (team_.observer()) team_.observer()->shadowsStarted(budget_);
    ++timing_.intervals;
}

bool RigShadowPlanner::endInterval(bool swap) {
    if (!intervalOpen_) return false;
    intervalOpen_ = false;
    const auto began = Clock::now();
    const bool parked = thread_->stopWithin(kSwapBound);
    stopWait_ += std::chrono::duration<double>(Clock::now() - began).count();
    if (!parked || !swap) {
        ++timing_.discarded;
        lastDiscarded_ = true; // its steps are counted once the thread has parked
        if (team_.observer()) team_.observer()->shadowsDiscarded();
        return false;
    }
    std::vector<long> planned(shadows_.size(), 0);
    for (std::size_t r = 0; r < shadows_.size(); ++r) {
        if (!open_[r]) continue;
        team_.exchangeAgent(static_cast<int>(r), shadows_[r].agent);
        planned[r] = thread_->planned(static_cast<int>(r));
    }
    ++timing_.swapped;
    if (team_.observer()) team_.observer()->shadowsSwapped(planned);
    return true;
}

// Swapped in; the after-learning steps are forgotten (the decision starts a new window).
void RigShadowPlanner::closeAtDecision() {
    endInterval(true);
    std::fill(plannedSinceDue_.begin(), plannedSinceDue_.end(), 0);
}

void RigShadowPlanner::drop(bool forgetPlanned) {
    endInterval(false);
    if (forgetPlanned) std::fill(plannedSinceDue_.begin(), plannedSinceDue_.end(), 0);
}

bool RigShadowPlanner::planning() const {
    return thread_->planning();
}

} // namespace coopdyna::rig
