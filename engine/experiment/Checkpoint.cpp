#include "experiment/Checkpoint.h"

#include "team/YieldDeadlockRule.h"

#include <algorithm>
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

// Format 2 adds the deadlock rule's state and the prioritized planner's queue; format 1 (without
// them) is refused: a run resumed from it could not go on as it would have.
constexpr int kFormat = 2;
constexpr std::string_view kMagic = "coopdyna-checkpoint 2";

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

void putCells(std::string& out, const std::vector<Cell>& cells) {
    for (const Cell c : cells)
        out += " " + std::to_string(c.row) + " " + std::to_string(c.col);
}

// The yield rule's memory of each robot, then the plan it is playing (docs/team-rules.md).
void putYieldState(std::string& out, const YieldDeadlockRule::State& s) {
    out += " plans " + std::to_string(s.plansStarted) + " completed " +
           std::to_string(s.plansCompleted);
    for (std::size_t r = 0; r < s.robots.size(); ++r) {
        const auto& m = s.robots[r];
        out += "\nyield " + std::to_string(r + 1) + " kept " + std::to_string(m.kept) + " since " +
               std::to_string(m.lastSinceTarget) + " cooldown " + std::to_string(m.cooldown) +
               " backoff " + std::to_string(m.backoff);
    }
    if (!s.plan) {
        out += "\nplan none";
        return;
    }
    const auto& p = *s.plan;
    out += "\nplan robots " + std::to_string(p.robots.size());
    for (const int r : p.robots)
        out += " " + std::to_string(r + 1);
    out += " next " + std::to_string(p.next) + " waits " + std::to_string(p.waits) + " steps " +
           std::to_string(p.steps.size());
    if (p.complete) out += " complete"; // found by the complete search (LaCAM)
    out += "\nstart";
    putCells(out, p.start);
    for (const auto& step : p.steps) {
        out += "\nstep";
        putCells(out, step);
    }
}

// Reads what putYieldState() wrote (after 'deadlock yield events ...'), checking every index and
// cell against `maze` and the rule's settings.
YieldDeadlockRule::State readYieldState(Reader& in, const Maze& maze, int robots,
                                        const YieldSettings& settings) {
    YieldDeadlockRule::State s;
    in.expect("plans");
    s.plansStarted = in.integer("plans", 0, 1L << 60);
    in.expect("completed");
    s.plansCompleted = in.integer("completed", 0, s.plansStarted);
    in.endOfLine();
    for (int r = 0; r < robots; ++r) {
        in.line("yield");
        if (in.integer("robot", 1, kMaxRobots) != r + 1) in.fail("robots out of order");
        YieldDeadlockRule::RobotMemory m;
        in.expect("kept");
        m.kept = static_cast<std::uint32_t>(in.integer("kept", 0, 0xFFFFFFFFL));
        in.expect("since");
        m.lastSinceTarget = in.integer("since", 0, 1L << 30);
        in.expect("cooldown");
        m.cooldown = static_cast<int>(in.integer("cooldown", 0, settings.maxRetryAfter));
        in.expect("backoff");
        m.backoff = static_cast<int>(
            in.integer("backoff", std::min(settings.retryAfter, settings.maxRetryAfter),
                       std::max(settings.retryAfter, settings.maxRetryAfter)));
        in.endOfLine();
        s.robots.push_back(m);
    }
    in.line("plan");
    const std::string_view kind = in.token("'none' or 'robots'");
    if (kind == "none") {
        in.endOfLine();
        return s;
    }
    if (kind != "robots") in.fail("expected 'none' or 'robots', found '" + std::string(kind) + "'");
    YieldDeadlockRule::Plan p;
    const long k = in.integer("robots", 1, robots);
    for (long i = 0; i < k; ++i) {
        const int r = static_cast<int>(in.integer("robot", 1, robots)) - 1;
        if (std::find(p.robots.begin(), p.robots.end(), r) != p.robots.end())
            in.fail("robot " + std::to_string(r + 1) + " twice in the plan");
        p.robots.push_back(r);
    }
    in.expect("next");
    const long next = in.integer("next", 0, 1L << 20);
    in.expect("waits");
    p.waits = static_cast<int>(in.integer("waits", 0, settings.maxPlanWaits));
    in.expect("steps");
    const long steps = in.integer("steps", next + 1, 1L << 20);
    p.next = static_cast<std::size_t>(next);
    const std::string kindOfPlan = in.rest();
    if (kindOfPlan == "complete")
        p.complete = true;
    else if (!kindOfPlan.empty())
        in.fail("unexpected '" + kindOfPlan + "'");
    const GridShape shape = maze.shape();
    const auto cells = [&](std::vector<Cell>& out) {
        for (long i = 0; i < k; ++i) {
            const Cell c{static_cast<int>(in.integer("row", 0, shape.rows() - 1)),
                         static_cast<int>(in.integer("column", 0, shape.cols() - 1))};
            if (maze.isObstacle(c)) in.fail("a plan cell on an obstacle");
            if (std::find(out.begin(), out.end(), c) != out.end())
                in.fail("two robots of the plan in one cell");
            out.push_back(c);
        }
        in.endOfLine();
    };
    in.line("start");
    cells(p.start);
    for (long t = 0; t < steps; ++t) {
        in.line("step");
        std::vector<Cell> step;
        cells(step);
        const std::vector<Cell>& before = t == 0 ? p.start : p.steps.back();
        for (long i = 0; i < k; ++i) {
            const Cell a = before[i], b = step[i];
            if (std::abs(a.row - b.row) + std::abs(a.col - b.col) > 1)
                in.fail("a plan step that is not a move to a neighbour or a wait");
            for (long j = 0; j < k; ++j)
                if (j != i && b == before[j] && step[j] == a)
                    in.fail("two robots of the plan swap");
        }
        p.steps.push_back(std::move(step));
    }
    s.plan = std::move(p);
    return s;
}

} // namespace

std::string writeCheckpoint(const GridExecutor& ex) {
    const GridShape& shape = ex.maze_.shape();
    std::string out(kMagic);
    out += "\nmaze " + std::to_string(shape.rows()) + " " + std::to_string(shape.cols());
    out += "\nrun " + std::to_string(ex.run_) + " tick " + std::to_string(ex.ticks_) + " robots " +
           std::to_string(ex.robots_.size());
    out += "\nchannel " + ex.channel_->state();
    out += std::string("\ndeadlock ") + deadlockRuleName(ex.config_.deadlock) + " events " +
           deadlockEventsName(ex.config_.deadlockEvents);
    if (const auto* yield = dynamic_cast<const YieldDeadlockRule*>(ex.resolver_.get()))
        putYieldState(out, yield->state(static_cast<int>(ex.robots_.size())));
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
        // The prioritized planner's queue (issue 14): (cell, priority) in cell order.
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
    const std::string_view format = in.token("the format");
    if (format == "1")
        in.fail("format 1, written by an older coopdyna, holds neither the deadlock rule's state "
                "nor the prioritized planner's queue, so the run cannot go on exactly as it would "
                "have; this coopdyna reads format " +
                std::to_string(kFormat) + ": start the run again");
    if (format != std::to_string(kFormat))
        in.fail("format '" + std::string(format) + "' is not " + std::to_string(kFormat));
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
    in.line("deadlock");
    const std::string_view rule = in.token("the deadlock rule");
    if (rule != deadlockRuleName(ex.config_.deadlock))
        in.fail("the checkpoint is of the " + std::string(rule) + " deadlock rule; this run has " +
                deadlockRuleName(ex.config_.deadlock));
    in.expect("events");
    const std::string_view events = in.token("the deadlock events");
    if (events != deadlockEventsName(ex.config_.deadlockEvents))
        in.fail("the checkpoint is of the " + std::string(events) +
                " deadlock events; this run has " + deadlockEventsName(ex.config_.deadlockEvents));
    auto* yield = dynamic_cast<YieldDeadlockRule*>(ex.resolver_.get());
    std::optional<YieldDeadlockRule::State> yieldState;
    if (yield)
        yieldState =
            readYieldState(in, ex.maze_, static_cast<int>(ex.robots_.size()), yield->settings());
    else
        in.endOfLine();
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
        // The prioritized planner's queue (issue 14; required since format 2).
        in.line("sweep");
        const long sweepCount = in.integer("count", 0, shape.cellCount());
        if (sweepCount > 0 && a.parameters().planner != PlannerKind::Prioritized)
            in.fail("a sweep queue for the " + std::string(plannerName(a.parameters().planner)) +
                    " planner, which has none");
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
    in.line("end");
    in.endOfLine();
    in.endOfText();
    // Everything parsed: only now does the executor change.
    ex.robots_ = std::move(robots);
    ex.run_ = static_cast<int>(run);
    ex.ticks_ = tick;
    ex.channel_->setState(channelState);
    if (yield && yieldState) yield->setState(*yieldState);
}

} // namespace coopdyna
