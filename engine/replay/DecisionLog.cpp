#include "replay/DecisionLog.h"

#include "grid/MazeFormat.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <variant>

namespace coopdyna::replay {

RecordingError::RecordingError(const std::string& source, long line, int column,
                               const std::string& what)
    : std::runtime_error(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                         what),
      line_(line) {}

namespace {

void appendInt(std::string& out, long v) {
    char buf[24];
    const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
    out.append(buf, end);
}

void appendCell(std::string& out, Cell c) {
    appendInt(out, c.row);
    out += '.';
    appendInt(out, c.col);
}

char actionLetter(const std::optional<Action>& a) {
    if (!a) return '-';
    switch (*a) {
    case Action::Up:
        return 'U';
    case Action::Right:
        return 'R';
    case Action::Down:
        return 'D';
    case Action::Left:
        return 'L';
    }
    return '?';
}

char outcomeLetter(StepOutcome o) {
    switch (o) {
    case StepOutcome::Moved:
        return 'm';
    case StepOutcome::BlockedByObstacle:
        return 'o';
    case StepOutcome::Stayed:
        return 's';
    }
    return '?';
}

void appendPayload(std::string& out, const TeamPayload& p) {
    if (const auto* o = std::get_if<ObstacleMessage>(&p)) {
        out += 'o';
        appendCell(out, o->cell);
    } else if (const auto* g = std::get_if<GoalMessage>(&p)) {
        out += 'g';
        appendCell(out, g->cell);
    } else if (const auto* f = std::get_if<FreeMessage>(&p)) {
        out += 'f';
        appendCell(out, f->cell);
    } else if (const auto* n = std::get_if<GoalGoneMessage>(&p)) {
        out += 'n';
        appendCell(out, n->cell);
    } else {
        const auto& v = std::get<SharedPolicyValue>(p);
        out += 'v';
        appendCell(out, v.entry.cell);
        out += '.';
        out += actionLetter(v.entry.action);
        out += '=';
        char buf[32];
        const auto end = std::to_chars(buf, buf + sizeof buf, v.value).ptr;
        out.append(buf, end);
    }
}

void appendSeconds(std::string& out, double s) {
    char buf[32];
    const int n = std::snprintf(buf, sizeof buf, "%.3f", s);
    out.append(buf, static_cast<std::size_t>(std::max(0, n)));
}

} // namespace

DecisionLogEncoder::DecisionLogEncoder(std::function<double()> clock) : clock_(std::move(clock)) {
    if (!clock_) {
        const auto start = std::chrono::steady_clock::now();
        clock_ = [start] {
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        };
    }
}

std::string DecisionLogEncoder::take() {
    flushPlanning();
    std::string text;
    text.swap(out_);
    return text;
}

void DecisionLogEncoder::header() {
    flushPlanning();
    out_ += kRecordingMagic;
    out_ += '\n';
}

void DecisionLogEncoder::runBegins(int run, bool rig) {
    flushPlanning();
    out_ += "run ";
    appendInt(out_, run);
    out_ += rig ? " rig\n" : " grid\n";
    leadingTrial_ = 0;
}

void DecisionLogEncoder::decided(const GridExecutor& ex, const std::vector<TeamMove>& moves) {
    flushPlanning();
    const auto& robots = ex.robots();
    int leading = 0;
    for (const RobotRun& r : robots)
        if (!r.finished) leading = std::max(leading, r.trial);
    if (leading != leadingTrial_) {
        leadingTrial_ = leading;
        out_ += "t ";
        appendInt(out_, leading);
        out_ += '\n';
    }
    ++decisions_;
    out_ += "d ";
    appendInt(out_, ex.ticks());
    out_ += ' ';
    appendSeconds(out_, fixedTime_ ? *fixedTime_ : clock_());
    fixedTime_.reset();
    for (std::size_t r = 0; r < robots.size() && r < moves.size(); ++r) {
        if (robots[r].finished) continue;
        const TeamMove& m = moves[r];
        const Cell from = robots[r].agent.position();
        out_ += ' ';
        appendInt(out_, static_cast<long>(r + 1));
        out_ += ':';
        appendCell(out_, from);
        out_ += ':';
        out_ += actionLetter(m.action);
        out_ += ':';
        out_ += outcomeLetter(m.outcome);
        if (m.forced) out_ += 'f';
        if (m.deadlock) out_ += 'k';
        if (m.action && m.outcome == StepOutcome::Moved &&
            neighbour(from, *m.action) == ex.maze().goal())
            out_ += 'g';
    }
    out_ += '\n';
}

namespace {

bool samePayload(const TeamPayload& a, const TeamPayload& b) {
    if (a.index() != b.index()) return false;
    if (const auto* o = std::get_if<ObstacleMessage>(&a))
        return o->cell == std::get<ObstacleMessage>(b).cell;
    if (const auto* g = std::get_if<GoalMessage>(&a))
        return g->cell == std::get<GoalMessage>(b).cell;
    const auto& v = std::get<SharedPolicyValue>(a);
    const auto& w = std::get<SharedPolicyValue>(b);
    return v.entry == w.entry && v.value == w.value;
}

} // namespace

// "l R [e] +SENT>RCV,RCV ... >RCV:PAYLOAD": what robot R sent, each followed by the robots it
// reached as sent; a delivery that differs from what was sent (the channel's noise) on its own.
void DecisionLogEncoder::learned(const GridExecutor&, int r, const TeamMove&,
                                 const RealStepReport& report,
                                 const std::vector<Delivery>& delivered) {
    flushPlanning();
    out_ += "l ";
    appendInt(out_, r + 1);
    if (report.legEnded) out_ += " e";
    std::vector<TeamPayload> sent;
    // In the order shareRealStep broadcasts them.
    if (report.discoveredObstacle) sent.emplace_back(ObstacleMessage{*report.discoveredObstacle});
    if (report.discoveredFree) sent.emplace_back(FreeMessage{*report.discoveredFree});
    if (report.goalGone) sent.emplace_back(GoalGoneMessage{*report.goalGone});
    if (report.discoveredGoal) sent.emplace_back(GoalMessage{*report.discoveredGoal});
    if (report.shared) sent.emplace_back(*report.shared);
    std::vector<char> told(delivered.size(), 0);
    for (const TeamPayload& p : sent) {
        out_ += " +";
        appendPayload(out_, p);
        char sep = '>';
        for (std::size_t i = 0; i < delivered.size(); ++i) {
            if (told[i] || !samePayload(delivered[i].payload, p)) continue;
            told[i] = 1;
            out_ += sep;
            sep = ',';
            appendInt(out_, delivered[i].receiver + 1);
        }
    }
    for (std::size_t i = 0; i < delivered.size(); ++i) {
        if (told[i]) continue;
        out_ += " >";
        appendInt(out_, delivered[i].receiver + 1);
        out_ += ':';
        appendPayload(out_, delivered[i].payload);
    }
    out_ += '\n';
}

void DecisionLogEncoder::planned(const GridExecutor&, int r, long minSteps, long maxSteps,
                                 long steps) {
    planned_ += steps;
    if (r < 0) return;
    if (planning_.size() <= static_cast<std::size_t>(r))
        planning_.resize(static_cast<std::size_t>(r) + 1);
    std::vector<PlanningRun>& runs = planning_[static_cast<std::size_t>(r)];
    if (!runs.empty() && runs.back().minSteps == minSteps && runs.back().maxSteps == maxSteps &&
        runs.back().steps == steps)
        ++runs.back().count;
    else
        runs.push_back({minSteps, maxSteps, steps, 1});
    planningHeld_ = true;
}

void DecisionLogEncoder::flushPlanning() {
    if (!planningHeld_) return;
    planningHeld_ = false;
    for (std::size_t r = 0; r < planning_.size(); ++r) {
        for (const PlanningRun& run : planning_[r]) {
            out_ += "p ";
            appendInt(out_, static_cast<long>(r + 1));
            out_ += ' ';
            appendInt(out_, run.minSteps);
            out_ += ' ';
            appendInt(out_, run.maxSteps);
            out_ += ' ';
            appendInt(out_, run.steps);
            if (run.count > 1) {
                out_ += " x";
                appendInt(out_, run.count);
            }
            out_ += '\n';
        }
        planning_[r].clear();
    }
}

namespace {

// " R:N" for every robot with a non-zero count.
void appendCounts(std::string& out, const std::vector<long>& counts) {
    for (std::size_t r = 0; r < counts.size(); ++r) {
        if (counts[r] == 0) continue;
        out += ' ';
        appendInt(out, static_cast<long>(r + 1));
        out += ':';
        appendInt(out, counts[r]);
    }
    out += '\n';
}

} // namespace

void DecisionLogEncoder::mazeChanged(const GridExecutor& executor) {
    flushPlanning();
    const std::string text = formatMaze(executor.maze());
    out_ += "m ";
    appendInt(out_, executor.ticks());
    out_ += ' ';
    appendInt(out_, static_cast<long>(text.size()));
    out_ += '\n';
    out_ += text;
    out_ += '\n';
}

void DecisionLogEncoder::shadowsStarted(const std::vector<long>& budget) {
    flushPlanning();
    out_ += 'i';
    appendCounts(out_, budget);
}

void DecisionLogEncoder::shadowsSwapped(const std::vector<long>& planned) {
    flushPlanning();
    for (long n : planned)
        planned_ += n;
    out_ += 's';
    appendCounts(out_, planned);
}

void DecisionLogEncoder::shadowsDiscarded() {
    flushPlanning();
    out_ += "z\n";
}

void DecisionLogEncoder::discardedPlanned(const std::vector<long>& planned) {
    flushPlanning();
    for (long n : planned)
        planned_ += n;
    out_ += 'x';
    appendCounts(out_, planned);
}

void DecisionLogEncoder::shadowStreams(const std::vector<std::string>& states) {
    flushPlanning();
    for (std::size_t r = 0; r < states.size(); ++r) {
        out_ += "h ";
        appendInt(out_, static_cast<long>(r + 1));
        out_ += ' ';
        out_ += states[r];
        out_ += '\n';
    }
}

void DecisionLogEncoder::checkpoint(char kind, long tick, std::string_view text) {
    flushPlanning();
    out_ += kind;
    out_ += ' ';
    appendInt(out_, tick);
    out_ += ' ';
    appendInt(out_, static_cast<long>(text.size()));
    out_ += '\n';
    out_ += text;
    out_ += '\n';
}

void DecisionLogEncoder::poses(double seconds,
                               const std::vector<std::optional<GroundPose>>& poses) {
    flushPlanning();
    out_ += "q ";
    appendSeconds(out_, seconds);
    char buf[64];
    lastPoses_.resize(poses.size());
    for (std::size_t r = 0; r < poses.size(); ++r) {
        const auto& p = poses[r];
        if (!p) {
            out_ += " -";
            lastPoses_[r].clear();
            continue;
        }
        // Millimetres and centiradians; "=" where the robot stands as in the last pose record.
        const int n = std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.2f", p->x, p->y, p->heading);
        const std::string_view text(buf, static_cast<std::size_t>(std::max(0, n)));
        out_ += ' ';
        if (text == lastPoses_[r]) {
            out_ += '=';
            continue;
        }
        out_ += text;
        lastPoses_[r].assign(text);
    }
    out_ += '\n';
}

long RecordingIndex::decisionCount() const {
    long n = 0;
    for (const RunIndex& r : runs)
        n += static_cast<long>(r.decisions.size());
    return n;
}

namespace {

// The first token of `line` and the rest.
std::string_view firstToken(std::string_view line) {
    return line.substr(0, std::min(line.find(' '), line.size()));
}

bool parseLong(std::string_view s, long& v) {
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && p == s.data() + s.size();
}

// The `i`-th space-separated token of `line` (0-based) and its column, or false.
bool tokenAt(std::string_view line, int i, std::string_view& token, int& column) {
    std::size_t at = 0;
    for (int k = 0;; ++k) {
        while (at < line.size() && line[at] == ' ')
            ++at;
        if (at >= line.size()) return false;
        const std::size_t end = std::min(line.find(' ', at), line.size());
        if (k == i) {
            token = line.substr(at, end - at);
            column = static_cast<int>(at) + 1;
            return true;
        }
        at = end;
    }
}

} // namespace

namespace {

// Scans `text`: a torn tail ends it, a malformed complete record throws.
RecordingIndex scan(std::string_view text, const std::string& source) {
    RecordingIndex index;
    std::size_t pos = 0;
    long line = 0;
    const auto fail = [&](long l, int col, const std::string& what) -> void {
        throw RecordingError(source, l, col, what);
    };
    while (pos < text.size()) {
        const std::size_t nl = text.find('\n', pos);
        if (nl == std::string_view::npos) break; // torn: a line without its end
        ++line;
        const std::string_view l = text.substr(pos, nl - pos);
        std::size_t next = nl + 1;
        if (line == 1) {
            if (l != kRecordingMagic)
                fail(1, 1, "not a recording (expected '" + std::string(kRecordingMagic) + "')");
            index.wholeBytes = next;
            pos = next;
            continue;
        }
        RecordEntry e;
        e.line = line;
        e.text = l;
        const std::string_view key = firstToken(l);
        std::string_view tok;
        int col = 1;
        const auto number = [&](int i, const char* what) {
            long v = 0;
            if (!tokenAt(l, i, tok, col))
                fail(line, static_cast<int>(l.size()) + 1, std::string("missing ") + what);
            if (!parseLong(tok, v))
                fail(line, col, std::string("bad ") + what + " '" + std::string(tok) + "'");
            return v;
        };
        if (key == "run") {
            e.kind = 'R';
            e.tick = number(1, "run number");
            if (!tokenAt(l, 2, tok, col) || (tok != "grid" && tok != "rig"))
                fail(line, col, "expected grid or rig after the run number");
            RunIndex run;
            run.run = static_cast<int>(e.tick);
            run.rig = tok == "rig";
            const std::size_t after = static_cast<std::size_t>(col - 1) + tok.size();
            run.config = after < l.size() ? l.substr(after + 1) : std::string_view();
            run.first = index.entries.size();
            if (!index.runs.empty()) index.runs.back().end = index.entries.size();
            index.runs.push_back(run);
        } else if (key == "c" || key == "r" || key == "m") {
            e.kind = key[0];
            e.tick = number(1, "decision");
            const long bytes = number(2, "size");
            if (bytes < 0) fail(line, col, "bad size");
            if (next + static_cast<std::size_t>(bytes) + 1 > text.size()) break; // torn block
            e.block = text.substr(next, static_cast<std::size_t>(bytes));
            if (text[next + static_cast<std::size_t>(bytes)] != '\n')
                fail(line + 1, 1,
                     "the checkpoint block is not " + std::to_string(bytes) + " bytes long");
            const long blockLines =
                static_cast<long>(std::count(e.block.begin(), e.block.end(), '\n')) + 1;
            next += static_cast<std::size_t>(bytes) + 1;
            line += blockLines;
        } else if (key == "d" || key == "t") {
            e.kind = key[0];
            e.tick = number(1, key == "d" ? "decision" : "trial");
        } else if (key == "l" || key == "p" || key == "h") {
            e.kind = key[0];
            e.tick = number(1, "robot");
        } else if (key == "i" || key == "s" || key == "z" || key == "x") {
            e.kind = key[0];
        } else if (key == "q") {
            e.kind = 'q';
        } else {
            fail(line, 1, "unknown record '" + std::string(key) + "'");
        }
        if (e.kind != 'R' && index.runs.empty())
            fail(line, 1, "a record before the first run line");
        if (e.kind == 'd') index.runs.back().decisions.push_back(index.entries.size());
        if (e.kind == 'c' || e.kind == 'r')
            index.runs.back().checkpoints.push_back(index.entries.size());
        index.entries.push_back(e);
        pos = next;
        index.wholeBytes = next;
    }
    if (!index.runs.empty()) index.runs.back().end = index.entries.size();
    return index;
}

} // namespace

RecordingIndex indexRecording(std::string_view text, const std::string& source) {
    if (text.empty()) throw RecordingError(source, 1, 1, "the recording is empty");
    return scan(text, source);
}

std::size_t wholeRecordBytes(std::string_view text) {
    return text.empty() ? 0 : scan(text, "recording.log").wholeBytes;
}

} // namespace coopdyna::replay
