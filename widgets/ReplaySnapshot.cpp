#include "ReplaySnapshot.h"

#include <QString>
#include <QStringList>
#include <cmath>
#include <limits>

namespace coopdyna {

std::vector<std::optional<GroundPose>> recordedPosesAt(const replay::RecordingIndex& index,
                                                       const replay::RunIndex& run, long k) {
    const std::size_t stop = k < static_cast<long>(run.decisions.size())
                                 ? run.decisions[static_cast<std::size_t>(k)]
                                 : run.end;
    std::vector<std::optional<GroundPose>> poses;
    std::vector<char> known;
    for (std::size_t e = stop; e-- > run.first;) {
        const replay::RecordEntry& entry = index.entries[e];
        if (entry.kind != 'q') continue;
        const QStringList tokens =
            QString::fromUtf8(entry.text.data(), static_cast<qsizetype>(entry.text.size()))
                .split(' ', Qt::SkipEmptyParts);
        const std::size_t robots =
            static_cast<std::size_t>(std::max<qsizetype>(0, tokens.size() - 2));
        if (poses.empty()) {
            poses.resize(robots);
            known.assign(robots, 0);
        }
        bool all = true;
        for (std::size_t r = 0; r < robots && r < poses.size(); ++r) {
            if (known[r]) continue;
            const QString& t = tokens[static_cast<qsizetype>(r + 2)];
            if (t == "=") {
                all = false;
                continue;
            }
            known[r] = 1;
            const QStringList xyz = t.split(',');
            if (xyz.size() == 3)
                poses[r] = GroundPose{xyz[0].toDouble(), xyz[1].toDouble(), xyz[2].toDouble()};
        }
        if (all) break;
    }
    return poses;
}

TeamSnapshot replaySnapshot(const replay::RunReplay& run, const replay::RecordingIndex& index,
                            const replay::RunIndex& runIndex, long k,
                            std::vector<double>& headings) {
    const GridExecutor& ex = run.executor();
    TeamSnapshot snap;
    snap.maze = ex.maze();
    snap.mode = ex.config().mode;
    snap.state = EngineState::Paused;
    snap.run = runIndex.run;
    snap.tick = ex.ticks();
    snap.rig = runIndex.rig;
    headings.resize(ex.robots().size(), 0.0);
    const std::vector<std::optional<GroundPose>> poses =
        runIndex.rig ? recordedPosesAt(index, runIndex, k)
                     : std::vector<std::optional<GroundPose>>{};
    for (std::size_t r = 0; r < ex.robots().size(); ++r) {
        const RobotRun& robot = ex.robots()[r];
        if (r < run.moves().size() && run.moves()[r].action && k > 0)
            headings[r] = headingOf(*run.moves()[r].action);
        RobotSnapshot s;
        s.id = static_cast<int>(r + 1);
        copyAgentTables(s, robot.agent);
        s.heading = headings[r];
        s.trial = std::min(robot.trial, ex.config().trials);
        s.legSteps = robot.legSteps;
        s.legDeadlocks = robot.legDeadlocks;
        s.finished = robot.finished;
        if (robot.finished) s.target.reset();
        if (r < poses.size() && poses[r]) {
            s.groundPose = poses[r];
            s.tracked = true;
        }
        snap.robots.push_back(std::move(s));
    }
    return snap;
}

std::vector<LegRecord> legsEndedAt(const TeamSnapshot& team, const std::vector<LegRecord>& runLegs,
                                   bool symmetric) {
    std::vector<long> ended(team.robots.size(), 0);
    for (std::size_t r = 0; r < team.robots.size(); ++r) {
        const RobotSnapshot& robot = team.robots[r];
        const long trialsDone = robot.trial - 1;
        ended[r] = robot.finished ? std::numeric_limits<long>::max()
                   : symmetric    ? 2 * trialsDone + (robot.leg == Leg::Back ? 1 : 0)
                                  : trialsDone;
    }
    std::vector<LegRecord> legs;
    std::vector<long> taken(team.robots.size(), 0);
    for (const LegRecord& leg : runLegs) {
        const auto r = static_cast<std::size_t>(leg.robot - 1);
        if (leg.robot < 1 || r >= ended.size() || taken[r] >= ended[r]) continue;
        ++taken[r];
        legs.push_back(leg);
    }
    return legs;
}

} // namespace coopdyna
