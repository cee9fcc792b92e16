#include "experiment/Checkpoint.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace coopdyna {

CheckpointError::CheckpointError(const std::string& source, int line, int column,
                                 const std::string& what)
    : std::runtime_error(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
                         what) {}

namespace {

constexpr std::string_view kMagic = "coopdyna-checkpoint 1";

void putFloat(std::string& out, float v) {
    char buf[32];
    const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr; // shortest text that round-trips
    out += ' ';
    out.append(buf, end);
}

// Reads the checkpoint line by line, token by token, remembering where each token stands.
class Reader {
public:
    Reader(std::string_view text, const std::string& source) : text_(text), source_(source) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw CheckpointError(source_, line_, column_, what);
    }

    // Moves to the next line, which must start with `keyword`.
    void line(std::string_view keyword) {
        if (pos_ > text_.size()) {
            column_ = 1;
            fail("ends early: expected '" + std::string(keyword) + "'");
        }
        const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
        current_ = text_.substr(pos_, end - pos_);
        pos_ = end + 1;
        ++line_;
        at_ = 0;
        const std::string_view k = token("'" + std::string(keyword) + "'");
        if (k != keyword)
            fail("expected '" + std::string(keyword) + "', found '" + std::string(k) + "'");
    }

    std::string_view token(const std::string& what) {
        while (at_ < current_.size() && current_[at_] == ' ')
            ++at_;
        column_ = static_cast<int>(at_) + 1;
        if (at_ >= current_.size()) fail("missing " + what);
        const std::size_t start = at_;
        while (at_ < current_.size() && current_[at_] != ' ')
            ++at_;
        return current_.substr(start, at_ - start);
    }

    void expect(std::string_view word) {
        const std::string_view t = token("'" + std::string(word) + "'");
        if (t != word) fail("expected '" + std::string(word) + "', found '" + std::string(t) + "'");
    }

    long integer(const std::string& what, long min, long max) {
        const std::string_view t = token(what);
        long v = 0;
        const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || p != t.data() + t.size())
            fail(what + ": '" + std::string(t) + "' is not a whole number");
        if (v < min || v > max)
            fail(what + ": " + std::to_string(v) + " is outside " + std::to_string(min) + ".." +
                 std::to_string(max));
        return v;
    }

    float number(const std::string& what) { return parse<float>(what); }
    double real(const std::string& what) { return parse<double>(what); }

    template <typename T> T parse(const std::string& what) {
        const std::string_view t = token(what);
        T v = 0;
        const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || p != t.data() + t.size() || !std::isfinite(v))
            fail(what + ": '" + std::string(t) + "' is not a finite number");
        return v;
    }

    // The rest of the line, as it is.
    std::string rest() {
        while (at_ < current_.size() && current_[at_] == ' ')
            ++at_;
        column_ = static_cast<int>(at_) + 1;
        const std::string out(current_.substr(at_));
        at_ = current_.size();
        return out;
    }

    // Whether the next line starts with `keyword` (an optional line); nothing is consumed.
    bool nextLineIs(std::string_view keyword) const {
        if (pos_ > text_.size()) return false;
        const std::string_view rest = text_.substr(pos_);
        return rest.substr(0, keyword.size()) == keyword &&
               (rest.size() == keyword.size() || rest[keyword.size()] == ' ' ||
                rest[keyword.size()] == '\n');
    }

    // Nothing but white space may follow the last line.
    void endOfText() {
        for (std::size_t i = pos_; i < text_.size(); ++i)
            if (text_[i] != '\n' && text_[i] != ' ' && text_[i] != '\r') {
                ++line_;
                column_ = 1;
                fail("unexpected text after 'end'");
            }
    }

    void endOfLine() {
        while (at_ < current_.size() && current_[at_] == ' ')
            ++at_;
        column_ = static_cast<int>(at_) + 1;
        if (at_ != current_.size()) fail("unexpected '" + std::string(current_.substr(at_)) + "'");
    }

private:
    std::string_view text_;
    const std::string& source_;
    std::size_t pos_ = 0;
    std::string_view current_;
    std::size_t at_ = 0;
    int line_ = 0;
    int column_ = 1;
};

} // namespace

std::string writeCheckpoint(const GridExecutor& ex) {
    const GridShape& shape = ex.maze_.shape();
    std::string out(kMagic);
    out += "\nmaze " + std::to_string(shape.rows()) + " " + std::to_string(shape.cols());
    out += "\nrun " + std::to_string(ex.run_) + " tick " + std::to_string(ex.ticks_) + " robots " +
           std::to_string(ex.robots_.size());
    out += "\nchannel " + ex.channel_->state();
    for (std::size_t r = 0; r < ex.robots_.size(); ++r) {
        const RobotRun& robot = ex.robots_[r];
        const DynaAgent& a = robot.agent;
        out += "\nrobot " + std::to_string(r + 1) + " trial " + std::to_string(robot.trial) +
               " steps " + std::to_string(robot.legSteps) + " deadlocks " +
               std::to_string(robot.legDeadlocks) + " forced " + std::to_string(robot.legForced) +
               " finished " + (robot.finished ? "1" : "0") + " leg " + legName(a.leg()) + " at " +
               std::to_string(a.position().row) + " " + std::to_string(a.position().col);
        out += "\nrng " + robot.rng.state();
        out += "\npolicy";
        for (int i = 0; i < shape.cellCount(); ++i)
            for (Action act : kAllActions)
                putFloat(out, a.policy().value(i, act));
        for (Leg leg : {Leg::Forward, Leg::Back}) {
            out += std::string("\n") + legName(leg);
            for (float v : a.evaluation(leg))
                putFloat(out, v);
        }
        out += "\nmap ";
        for (int i = 0; i < shape.cellCount(); ++i) {
            const CellKnowledge k = a.model().knowledge(i);
            out += k == CellKnowledge::Free ? '.' : k == CellKnowledge::Obstacle ? '#' : '?';
        }
        out += "\nknown " + std::to_string(a.model().knownFree().size());
        for (int i : a.model().knownFree())
            out += " " + std::to_string(i);
        const auto goal = a.model().goal();
        out += goal ? "\ngoal " + std::to_string(goal->row) + " " + std::to_string(goal->col)
                    : "\ngoal none";
        out += "\npending " + std::to_string(a.pendingValues().size());
        for (const auto& [slot, p] : a.pendingValues()) {
            char offset[40];
            const auto end = std::to_chars(offset, offset + sizeof offset, p.offset).ptr;
            out += " " + std::to_string(slot) + " " + std::to_string(p.count) + " " +
                   std::string(offset, end);
        }
        const auto counts = a.decisionCounts();
        out += "\ndecisions " + std::to_string(counts.size());
        for (const auto& [cell, n] : counts)
            out += " " + std::to_string(cell) + " " + std::to_string(n);
        // The prioritized planner's queue (since issue 14; a checkpoint without it has none).
        const auto sweep = a.sweepEntries();
        out += "\nsweep " + std::to_string(sweep.size());
        for (const auto& [cell, priority] : sweep) {
            out += " " + std::to_string(cell);
            putFloat(out, priority);
        }
    }
    out += "\nend\n";
    return out;
}

void restoreCheckpoint(GridExecutor& ex, std::string_view text, const std::string& source) {
    Reader in(text, source);
    in.line("coopdyna-checkpoint");
    in.expect("1");
    in.endOfLine();
    const GridShape& shape = ex.maze_.shape();
    in.line("maze");
    if (in.integer("rows", 1, kMaxMazeSide) != shape.rows() ||
        in.integer("columns", 1, kMaxMazeSide) != shape.cols())
        in.fail("the checkpoint is of a maze of another size");
    in.line("run");
    const long run = in.integer("run", 1, 1L << 40);
    in.expect("tick");
    const long tick = in.integer("tick", 0, 1L << 60);
    in.expect("robots");
    if (in.integer("robots", 1, kMaxRobots) != static_cast<long>(ex.robots_.size()))
        in.fail("the checkpoint is of another number of robots");
    in.line("channel");
    const std::string channelState = in.rest();
    {
        // Check without touching the executor's own channel.
        LossyTeamChannel probe(1, 0, 0, 1);
        if (!channelState.empty() && !probe.setState(channelState)) in.fail("not a channel state");
    }
    std::vector<RobotRun> robots = ex.robots_;
    for (std::size_t r = 0; r < robots.size(); ++r) {
        RobotRun& robot = robots[r];
        DynaAgent& a = robot.agent;
        in.line("robot");
        if (in.integer("robot", 1, kMaxRobots) != static_cast<long>(r + 1))
            in.fail("robots out of order");
        in.expect("trial");
        robot.trial = static_cast<int>(in.integer("trial", 1, 1L << 30));
        in.expect("steps");
        robot.legSteps = static_cast<int>(in.integer("steps", 0, 1L << 30));
        in.expect("deadlocks");
        robot.legDeadlocks = static_cast<int>(in.integer("deadlocks", 0, 1L << 30));
        in.expect("forced");
        robot.legForced = static_cast<int>(in.integer("forced", 0, 1L << 30));
        in.expect("finished");
        robot.finished = in.integer("finished", 0, 1) == 1;
        in.expect("leg");
        const std::string_view leg = in.token("leg");
        if (leg != "forward" && leg != "back") in.fail("leg must be forward or back");
        a.setLeg(leg == "forward" ? Leg::Forward : Leg::Back);
        in.expect("at");
        const Cell at{static_cast<int>(in.integer("row", 0, shape.rows() - 1)),
                      static_cast<int>(in.integer("column", 0, shape.cols() - 1))};
        if (ex.maze_.isObstacle(at)) in.fail("the robot stands on an obstacle");
        a.setPosition(at);
        in.endOfLine();
        in.line("rng");
        if (!robot.rng.setState(in.rest())) in.fail("not a random-stream state");
        in.line("policy");
        const float limit = static_cast<float>(a.parameters().policyLimit);
        for (int i = 0; i < shape.cellCount(); ++i)
            for (Action act : kAllActions) {
                const float v = in.number("policy value");
                if (std::abs(v) > limit) in.fail("policy value beyond the policy limit");
                a.mutablePolicy().set(i, act, v);
            }
        in.endOfLine();
        for (Leg l : {Leg::Forward, Leg::Back}) {
            in.line(legName(l));
            for (float& v : a.mutableEvaluation(l))
                v = in.number("evaluation");
            in.endOfLine();
        }
        in.line("map");
        const std::string map = in.rest();
        if (static_cast<int>(map.size()) != shape.cellCount())
            in.fail("the map has the wrong size");
        for (char c : map)
            if (c != '.' && c != '#' && c != '?')
                in.fail(std::string("unexpected map cell '") + c + "'");
        in.line("known");
        const long knownCount = in.integer("count", 1, shape.cellCount());
        WorldModel model(shape, a.home());
        std::vector<int> order;
        for (long k = 0; k < knownCount; ++k) {
            const int i = static_cast<int>(in.integer("cell", 0, shape.cellCount() - 1));
            if (map[i] != '.') in.fail("a known-free cell that the map does not show free");
            order.push_back(i);
        }
        in.endOfLine();
        for (int i : order)
            model.markFree(shape.cellAt(i));
        for (int i = 0; i < shape.cellCount(); ++i) {
            if (map[i] == '#') model.markObstacle(shape.cellAt(i));
            if (map[i] == '.' && model.knowledge(i) != CellKnowledge::Free)
                in.fail("a free cell missing from the known list");
        }
        in.line("goal");
        const std::string goal = in.rest();
        if (goal != "none") {
            int gr = -1, gc = -1;
            if (std::sscanf(goal.c_str(), "%d %d", &gr, &gc) != 2 || !shape.contains({gr, gc}))
                in.fail("goal must be 'none' or a row and column inside the maze");
            model.markGoal({gr, gc});
        }
        if (model.knowledge(at) != CellKnowledge::Free)
            in.fail("the robot stands on a cell its map does not know");
        a.mutableModel() = model;
        in.line("pending");
        const long pendingCount =
            in.integer("count", 0, static_cast<long>(shape.cellCount()) * kActionCount);
        DynaAgent::PendingAverages pending;
        for (long k = 0; k < pendingCount; ++k) {
            const int slot = static_cast<int>(
                in.integer("entry", 0, static_cast<long>(shape.cellCount()) * kActionCount - 1));
            if (pending.count(slot)) in.fail("entry " + std::to_string(slot) + " twice");
            DynaAgent::PendingAverage p;
            p.count = static_cast<int>(in.integer("count", 1, 1L << 30));
            p.offset = in.real("offset");
            pending[slot] = p;
        }
        in.endOfLine();
        a.setPendingValues(std::move(pending));
        in.line("decisions");
        const long decisionCount = in.integer("count", 0, shape.cellCount());
        std::vector<std::pair<int, int>> counts;
        for (long k = 0; k < decisionCount; ++k) {
            const int cell = static_cast<int>(in.integer("cell", 0, shape.cellCount() - 1));
            counts.emplace_back(cell, static_cast<int>(in.integer("decisions", 0, 65535)));
        }
        in.endOfLine();
        a.setDecisionCounts(counts);
        if (in.nextLineIs("sweep")) {
            in.line("sweep");
            const bool prioritized = a.parameters().planner == PlannerKind::Prioritized;
            const long sweepCount = in.integer("count", 0, prioritized ? shape.cellCount() : 0);
            std::vector<std::pair<int, float>> sweep;
            for (long k = 0; k < sweepCount; ++k) {
                const int cell = static_cast<int>(in.integer("cell", 0, shape.cellCount() - 1));
                const float priority = in.number("priority");
                if (!(priority >= 0)) in.fail("a queued priority must not be negative");
                sweep.emplace_back(cell, priority);
            }
            if (!a.setSweepEntries(sweep)) in.fail("a cell queued twice");
            in.endOfLine();
        }
    }
    in.line("end");
    in.endOfLine();
    in.endOfText();
    // Everything parsed: only now does the executor change.
    ex.robots_ = std::move(robots);
    ex.run_ = static_cast<int>(run);
    ex.ticks_ = tick;
    ex.channel_->setState(channelState);
}

} // namespace coopdyna
