#include "replay/RunReplay.h"

#include "experiment/Checkpoint.h"

namespace coopdyna::replay {

RunReplay::RunReplay(const RecordingIndex& index, std::size_t run, const Maze& maze,
                     const ExperimentConfig& config, std::string source)
    : index_(index), run_(run), maze_(maze), config_(config), source_(std::move(source)) {
    fresh();
}

void RunReplay::fresh() {
    replay_ = std::make_unique<TeamReplay>(maze_, config_, runIndex().run, runIndex().rig);
    next_ = runIndex().first + 1; // after the run record
    decision_ = 0;
}

long RunReplay::tickOf(long k) const {
    if (k < 1 || k > decisions()) return 0;
    return index_.entries[runIndex().decisions[static_cast<std::size_t>(k - 1)]].tick;
}

long RunReplay::decisionOfTrial(int trial, long decision) const {
    const RunIndex& ri = runIndex();
    int leading = 0;
    long seen = 0;
    long k = 0;
    for (std::size_t e = ri.first; e < ri.end; ++e) {
        const RecordEntry& entry = index_.entries[e];
        if (entry.kind == 't') leading = static_cast<int>(entry.tick);
        if (entry.kind != 'd') continue;
        ++k;
        if (leading == trial && ++seen == decision) return k;
    }
    return -1;
}

std::string RunReplay::replayEntries(std::size_t from, std::size_t to, long* checkpoints) {
    for (std::size_t e = from; e < to; ++e) {
        const RecordEntry& entry = index_.entries[e];
        if (entry.kind == 'd') ++decision_;
        if (entry.kind == 'c' && !checkpoints) continue; // a seek checks the decisions only
        if (entry.kind == 'r') {
            // A resume: the run went on from this checkpoint (decisions after it may repeat).
            try {
                replay_->restore(entry.block, source_ + ":" + std::to_string(entry.line + 1));
            } catch (const CheckpointError& err) {
                next_ = e + 1;
                return err.what();
            }
            continue;
        }
        std::string difference = replay_->step(entry, source_);
        if (!difference.empty()) {
            next_ = e + 1;
            return difference;
        }
        if (entry.kind == 'c' && checkpoints) ++*checkpoints;
    }
    next_ = to;
    return {};
}

std::string RunReplay::seek(long k) {
    const RunIndex& ri = runIndex();
    if (k < 0) k = 0;
    if (k > decisions()) k = decisions();
    // Stop before the next decision record (its moves are drawn from this state).
    const std::size_t stop = k < decisions() ? ri.decisions[static_cast<std::size_t>(k)] : ri.end;
    // The nearest checkpoint before the stop.
    std::size_t from = ri.first + 1;
    std::optional<std::size_t> checkpoint;
    for (std::size_t c : ri.checkpoints)
        if (c < stop) checkpoint = c;
    // Going on from where the replay stands is as good when it stands after that checkpoint.
    const bool forward = next_ <= stop && (!checkpoint || next_ > *checkpoint);
    lastRestored_ = false;
    const long before = decision_;
    if (!forward) {
        if (checkpoint) {
            const RecordEntry& c = index_.entries[*checkpoint];
            try {
                replay_->restore(c.block, source_ + ":" + std::to_string(c.line + 1),
                                 c.kind == 'r');
            } catch (const CheckpointError& err) {
                return err.what();
            }
            from = *checkpoint + 1;
            // A checkpoint of an unchanged world does not carry the team's real steps (issue
            // 29's clock): they are the learning records since the run (or its resume) began.
            if (c.kind == 'c' && c.block.find("\nworld ") == std::string_view::npos) {
                long steps = 0;
                for (std::size_t e = *checkpoint; e-- > ri.first;) {
                    const char kind = index_.entries[e].kind;
                    if (kind == 'r') break;
                    if (kind == 'l') ++steps;
                }
                replay_->setRealSteps(steps);
            }
            // A planning interval that was running at the checkpoint: its shadows were copies
            // of the learners as the checkpoint has them.
            for (std::size_t e = *checkpoint; c.kind == 'c' && e-- > ri.first;) {
                const char kind = index_.entries[e].kind;
                if (kind == 'd' || kind == 's' || kind == 'z' || kind == 'x' || kind == 'r') break;
                if (kind == 'i') {
                    if (std::string d = replay_->step(index_.entries[e], source_); !d.empty())
                        return d;
                    break;
                }
            }
            // The decision records up to the checkpoint.
            decision_ = 0;
            for (std::size_t d : ri.decisions)
                if (d < *checkpoint) ++decision_;
            lastRestored_ = true;
        } else {
            fresh();
        }
        replay_->setVerifying(false);
    } else {
        from = next_;
    }
    const long start = forward ? before : decision_;
    std::string difference = replayEntries(from, stop, nullptr);
    lastReplayed_ = decision_ - start;
    return difference;
}

std::string RunReplay::verify(long* checkpointsChecked, long* decisionsChecked) {
    fresh();
    replay_->setVerifying(true);
    long checked = 0;
    std::string difference = replayEntries(next_, runIndex().end, &checked);
    if (checkpointsChecked) *checkpointsChecked = checked;
    if (decisionsChecked) *decisionsChecked = decision_;
    return difference;
}

} // namespace coopdyna::replay
