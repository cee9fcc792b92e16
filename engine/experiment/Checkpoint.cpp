#include "experiment/Checkpoint.h"

#include "planners/Planner.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace coopdyna {

namespace {

// Format 2 adds the deadlock rule's state and the prioritized planner's queue; format 1 (without
// them) is refused: a run resumed from it could not go on as it would have.
constexpr int kFormat = 2;
constexpr std::string_view kMagic = "coopdyna-checkpoint 2";

} // namespace

std::string writeCheckpoint(const GridExecutor& ex) {
    const GridShape& shape = ex.maze_.shape();
    std::string out(kMagic);
    out += "\nmaze " + std::to_string(shape.rows()) + " " + std::to_string(shape.cols());
    // The world as it is now and the clock of the scripted changes and the step budget: only for
    // a run that has them (or whose world was changed), so other checkpoints read as before.
    if (!ex.config_.changes.empty() || ex.config_.stepBudget > 0 || ex.mazeChanged_) {
        out += "\nworld steps " + std::to_string(ex.realSteps_) + " changes " +
               std::to_string(ex.changesApplied_) + " changed " + (ex.mazeChanged_ ? "1" : "0") +
               " goal " + std::to_string(ex.maze_.goal().row) + " " +
               std::to_string(ex.maze_.goal().col) + " cells ";
        for (int i = 0; i < shape.cellCount(); ++i)
            out += ex.maze_.isObstacle(shape.cellAt(i)) ? '#' : '.';
    }
    out += "\nrun " + std::to_string(ex.run_) + " tick " + std::to_string(ex.ticks_) + " robots " +
           std::to_string(ex.robots_.size());
    out += "\nchannel " + ex.channel_->state();
    out += "\ndeadlock " + std::string(ex.resolver_->name()) + " events " +
           deadlockEventsName(ex.config_.deadlockEvents);
    ex.resolver_->writeState(out, static_cast<int>(ex.robots_.size()));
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
                appendFloat(out, a.policy().value(i, act));
        for (Leg leg : {Leg::Forward, Leg::Back}) {
            out += std::string("\n") + legName(leg);
            for (float v : a.evaluation(leg))
                appendFloat(out, v);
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
        // The planner's own state (the prioritized planner's queue, issue 14; the line's keyword
        // is format 2's).
        out += "\nsweep";
        a.planner().writeState(out);
    }
    out += "\nend\n";
    return out;
}

void restoreCheckpoint(GridExecutor& ex, std::string_view text, const std::string& source) {
    StateReader in(text, source);
    in.line("coopdyna-checkpoint");
    const std::string_view format = in.token("the format");
    if (format == "1")
        in.fail("format 1, written by an older coopdyna, holds neither the deadlock rule's state "
                "nor the planner's queue, so the run cannot go on exactly as it would "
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
    // The optional world line (a run with scripted changes, a step budget or a changed world).
    Maze world = ex.maze_;
    long realSteps = 0;
    std::size_t changesApplied = 0;
    bool changed = false;
    if (in.nextLineIs("world")) {
        in.line("world");
        in.expect("steps");
        realSteps = in.integer("steps", 0, 1L << 60);
        in.expect("changes");
        changesApplied = static_cast<std::size_t>(in.integer("changes", 0, 1L << 30));
        if (changesApplied > ex.config_.changes.size())
            in.fail("the checkpoint has applied " + std::to_string(changesApplied) +
                    " scripted changes; this run has " + std::to_string(ex.config_.changes.size()));
        in.expect("changed");
        changed = in.integer("changed", 0, 1) == 1;
        in.expect("goal");
        const Cell goal{static_cast<int>(in.integer("goal row", 0, shape.rows() - 1)),
                        static_cast<int>(in.integer("goal column", 0, shape.cols() - 1))};
        in.expect("cells");
        const std::string cells(in.token("the cells"));
        if (static_cast<int>(cells.size()) != shape.cellCount())
            in.fail("the world has the wrong size");
        for (int i = 0; i < shape.cellCount(); ++i) {
            if (cells[i] != '.' && cells[i] != '#')
                in.fail(std::string("unexpected world cell '") + cells[i] + "'");
            world.setObstacle(shape.cellAt(i), cells[i] == '#');
        }
        if (world.isObstacle(goal)) in.fail("the world's goal is an obstacle");
        world.setGoal(goal);
        in.endOfLine();
    }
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
    if (rule != ex.resolver_->name())
        in.fail("the checkpoint is of the " + std::string(rule) + " deadlock rule; this run has " +
                std::string(ex.resolver_->name()));
    in.expect("events");
    const std::string_view events = in.token("the deadlock events");
    if (events != deadlockEventsName(ex.config_.deadlockEvents))
        in.fail("the checkpoint is of the " + std::string(events) +
                " deadlock events; this run has " + deadlockEventsName(ex.config_.deadlockEvents));
    // The rule's own state, read into a copy: the executor changes only once all is read.
    std::unique_ptr<DeadlockResolver> resolver = ex.resolver_->clone();
    resolver->readState(in, world, static_cast<int>(ex.robots_.size()));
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
        if (world.isObstacle(at)) in.fail("the robot stands on an obstacle");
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
        // The planner's own state (required since format 2).
        in.line("sweep");
        a.mutablePlanner().readState(in, a);
        in.endOfLine();
    }
    in.line("end");
    in.endOfLine();
    in.endOfText();
    // Everything parsed: only now does the executor change.
    ex.robots_ = std::move(robots);
    ex.maze_ = std::move(world);
    ex.realSteps_ = realSteps;
    ex.changesApplied_ = changesApplied;
    ex.mazeChanged_ = changed;
    ex.run_ = static_cast<int>(run);
    ex.ticks_ = tick;
    ex.channel_->setState(channelState);
    ex.resolver_ = std::move(resolver);
}

} // namespace coopdyna
