#include "replay/TeamReplay.h"

#include "experiment/Checkpoint.h"
#include "grid/MazeFormat.h"

#include <algorithm>
#include <atomic>
#include <charconv>

namespace coopdyna::replay {

namespace {

std::string_view withoutNewline(std::string_view s) {
    while (!s.empty() && s.back() == '\n')
        s.remove_suffix(1);
    return s;
}

// The i-th space-separated token (0-based), or "".
std::string_view token(std::string_view line, int i) {
    std::size_t at = 0;
    for (int k = 0; at < line.size(); ++k) {
        while (at < line.size() && line[at] == ' ')
            ++at;
        const std::size_t end = std::min(line.find(' ', at), line.size());
        if (k == i) return line.substr(at, end - at);
        at = end;
    }
    return {};
}

long number(std::string_view s) {
    long v = 0;
    std::from_chars(s.data(), s.data() + s.size(), v);
    return v;
}

// The first token that differs between two lines, as "'recorded' vs 'replayed'".
std::string tokenDifference(std::string_view recorded, std::string_view replayed) {
    for (int i = 0;; ++i) {
        const std::string_view a = token(recorded, i);
        const std::string_view b = token(replayed, i);
        if (a.empty() && b.empty()) break;
        if (a != b)
            return "recorded '" + std::string(a.empty() ? "(nothing)" : a) + "', replayed '" +
                   std::string(b.empty() ? "(nothing)" : b) + "'";
    }
    return "recorded '" + std::string(recorded) + "', replayed '" + std::string(replayed) + "'";
}

} // namespace

std::string checkpointDifference(std::string_view recorded, std::string_view replayed) {
    if (recorded == replayed) return {};
    const std::size_t n = std::min(recorded.size(), replayed.size());
    std::size_t at = 0;
    while (at < n && recorded[at] == replayed[at])
        ++at;
    const std::size_t lineStart = at == 0 ? 0 : recorded.rfind('\n', at - 1) + 1;
    const long line = static_cast<long>(std::count(recorded.begin(), recorded.begin() + at, '\n'));
    const auto lineOf = [lineStart](std::string_view s) {
        const std::size_t end = std::min(s.find('\n', lineStart), s.size());
        std::string_view l = lineStart <= s.size() ? s.substr(lineStart, end - lineStart) : "";
        return std::string(l.substr(0, 80));
    };
    return "checkpoint line " + std::to_string(line + 1) + " column " +
           std::to_string(at - lineStart + 1) + ": recorded '" + lineOf(recorded) +
           "', replayed '" + lineOf(replayed) + "'";
}

TeamReplay::TeamReplay(const Maze& maze, const ExperimentConfig& config, int run, bool rig)
    : executor_(maze, config, run), shadowSeed_(runSeed(config.seed, run)),
      encoder_([] { return 0.0; }), rig_(rig) {
    executor_.setObserver(&encoder_);
    moves_.resize(static_cast<std::size_t>(config.robots));
    if (rig && config.planning == PlanningMode::Auto) resetShadows();
}

// As RigTrialSupervisor's constructor: each shadow a copy of its learner, its stream seeded.
void TeamReplay::resetShadows() {
    shadows_.clear();
    for (std::size_t r = 0; r < executor_.robots().size(); ++r)
        shadows_.push_back({executor_.robots()[r].agent,
                            Random(mixSeed(shadowSeed_, 300 + static_cast<std::uint64_t>(r)))});
    budget_.assign(shadows_.size(), 0);
}

void TeamReplay::restore(std::string_view checkpoint, const std::string& source, bool resumed) {
    restoreCheckpoint(executor_, checkpoint, source);
    pendingLearning_ = 0;
    encoder_.take();
    if (!shadows_.empty()) {
        if (resumed)
            resetShadows(); // a resumed run's supervisor is new
        else
            std::fill(budget_.begin(), budget_.end(), 0);
    }
}

// The planning thread's calls for one robot (rig/PlanningThread.cpp): slices of at most
// kShadowSliceSteps within the interval's budget, each planned in chunks until `steps` are done.
void TeamReplay::planShadow(std::size_t r, long steps) {
    const std::atomic<bool> never{false};
    long done = 0;
    while (done < steps) {
        const long slice = std::min(kShadowSliceSteps, budget_[r] - done);
        if (slice <= 0) break;
        const long want = std::min(slice, steps - done);
        const long got = shadows_[r].agent.planUntil(shadows_[r].rng, never, 0, want);
        done += got;
        if (got < want) break; // the planner had nothing left worth planning
    }
}

std::string TeamReplay::shadowRecord(const RecordEntry& e, const std::string& where) {
    if (shadows_.empty())
        return where + ": a planning-shadow record in a run without `--planning auto`";
    std::vector<long> counts(shadows_.size(), 0);
    for (int i = 1;; ++i) {
        const std::string_view t = token(e.text, i);
        if (t.empty()) break;
        const std::size_t colon = t.find(':');
        const long r = number(t.substr(0, colon)) - 1;
        if (colon == std::string_view::npos || r < 0 || r >= static_cast<long>(counts.size()))
            return where + ": bad planning-shadow entry '" + std::string(t) + "'";
        counts[static_cast<std::size_t>(r)] = number(t.substr(colon + 1));
    }
    switch (e.kind) {
    case 'i': // copies of the live learners, as resumePlanning makes them
        for (std::size_t r = 0; r < shadows_.size(); ++r) {
            budget_[r] = counts[r];
            if (counts[r] > 0) shadows_[r].agent = executor_.robots()[r].agent;
        }
        break;
    case 's':
        for (std::size_t r = 0; r < shadows_.size(); ++r) {
            if (budget_[r] <= 0) continue;
            planShadow(r, counts[r]);
            executor_.exchangeAgent(static_cast<int>(r), shadows_[r].agent);
        }
        std::fill(budget_.begin(), budget_.end(), 0);
        break;
    case 'z': // the steps come with the 'x' record, once the thread has parked
        break;
    case 'x':
        for (std::size_t r = 0; r < shadows_.size(); ++r)
            if (budget_[r] > 0) planShadow(r, counts[r]); // on the copy, then dropped
        std::fill(budget_.begin(), budget_.end(), 0);
        break;
    }
    return {};
}

std::string TeamReplay::step(const RecordEntry& e, const std::string& source) {
    const std::string where = source + ":" + std::to_string(e.line);
    switch (e.kind) {
    case 'd': {
        if (pendingLearning_ > 0)
            return "decision " + std::to_string(executor_.ticks() + 1) + " (" + where +
                   "): decided before every robot learned decision " +
                   std::to_string(executor_.ticks());
        const std::string_view seconds = token(e.text, 2);
        double t = 0;
        std::from_chars(seconds.data(), seconds.data() + seconds.size(), t);
        encoder_.setTime(t);
        Maze scene = executor_.maze();
        if (rig_)
            for (const RobotRun& r : executor_.robots())
                if (r.finished) scene.setObstacle(r.agent.position(), true);
        moves_ = executor_.decide(scene);
        pendingLearning_ = 0;
        for (const RobotRun& r : executor_.robots())
            if (!r.finished) ++pendingLearning_;
        std::string out = encoder_.take();
        std::string_view mine = withoutNewline(out);
        if (mine.starts_with("t ")) mine.remove_prefix(std::min(mine.find('\n') + 1, mine.size()));
        // The time is the recording's; the rest must be what the replay draws.
        if (mine != e.text)
            return "decision " + std::to_string(executor_.ticks()) + " (" + where +
                   "): the moves differ: " + tokenDifference(e.text, mine);
        return {};
    }
    case 'l': {
        const long r = e.tick - 1;
        if (r < 0 || r >= static_cast<long>(executor_.robots().size()))
            return where + ": no robot " + std::to_string(e.tick);
        if (pendingLearning_ <= 0 || executor_.robots()[static_cast<std::size_t>(r)].finished)
            return "decision " + std::to_string(executor_.ticks()) + " (" + where + "): robot " +
                   std::to_string(e.tick) + " has no step to learn";
        executor_.apply(static_cast<int>(r), moves_[static_cast<std::size_t>(r)]);
        --pendingLearning_;
        const std::string out = encoder_.take();
        if (withoutNewline(out) != e.text)
            return "decision " + std::to_string(executor_.ticks()) + " (" + where + "): robot " +
                   std::to_string(e.tick) +
                   " learned otherwise: " + tokenDifference(e.text, withoutNewline(out));
        return {};
    }
    case 'p': {
        const long r = e.tick - 1;
        const long minSteps = number(token(e.text, 2));
        const long maxSteps = number(token(e.text, 3));
        const long steps = number(token(e.text, 4));
        const std::string_view repeat = token(e.text, 5);
        const long count = repeat.starts_with('x') ? number(repeat.substr(1)) : 1;
        if (count < 1 || r < 0 || r >= static_cast<long>(executor_.robots().size()) ||
            steps < minSteps || steps > maxSteps)
            return where + ": a planning record that cannot be";
        // Planning that stopped at its minimum is asked again as such; planning that the clock
        // stopped later is asked for exactly the steps it made (the same chunks: min, then 64s).
        const std::atomic<bool> stop{steps == minSteps};
        for (long i = 0; i < count; ++i) {
            const long done = executor_.plan(static_cast<int>(r), stop, minSteps,
                                             steps == minSteps ? maxSteps : steps);
            if (done != steps)
                return "decision " + std::to_string(executor_.ticks()) + " (" + where +
                       "): robot " + std::to_string(e.tick) + " planned " + std::to_string(done) +
                       " steps, recorded " + std::to_string(steps);
        }
        encoder_.take();
        return {};
    }
    case 'c': {
        const std::string mine = writeCheckpoint(executor_);
        if (const std::string d = checkpointDifference(e.block, mine); !d.empty())
            return "decision " + std::to_string(e.tick) + " (" + where +
                   "): the checkpoint is not reproduced: " + d;
        return {};
    }
    case 'r':
        restore(e.block, where, true);
        return {};
    case 'm': // an operator's edit of the world, from the next decision on
        try {
            executor_.changeMaze(parseMaze(e.block, where));
        } catch (const std::exception& err) {
            return "decision " + std::to_string(executor_.ticks()) + " (" + where +
                   "): the recorded maze change cannot be made: " + err.what();
        }
        encoder_.take();
        return {};
    case 'i':
    case 's':
    case 'z':
    case 'x':
        return shadowRecord(e, where);
    case 'h': {
        const std::size_t r = static_cast<std::size_t>(e.tick - 1);
        const std::string_view text =
            e.text.substr(std::min(e.text.size(), token(e.text, 1).size() + 3));
        if (shadows_.empty() || e.tick < 1 || r >= shadows_.size())
            return where + ": not a planning shadow's stream";
        if (verifying_) {
            if (shadows_[r].rng.state() != text)
                return "decision " + std::to_string(executor_.ticks()) + " (" + where +
                       "): robot " + std::to_string(e.tick) +
                       "'s planning shadow drew otherwise (its stream differs)";
        } else if (!shadows_[r].rng.setState(std::string(text))) {
            return where + ": not a planning shadow's stream";
        }
        return {};
    }
    default:
        return {};
    }
}

} // namespace coopdyna::replay
