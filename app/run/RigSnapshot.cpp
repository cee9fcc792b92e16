#include "RigSnapshot.h"

#include <QDir>
#include <QObject>
#include <QSaveFile>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace coopdyna {

QImage toImage(const cv::Mat& bgr) {
    if (bgr.empty() || bgr.type() != CV_8UC3) return {};
    return QImage(bgr.data, bgr.cols, bgr.rows, static_cast<qsizetype>(bgr.step),
                  QImage::Format_BGR888)
        .copy();
}

std::string commandText(const DriveCommand& c) {
    if (!c.drive && std::abs(c.differential) < 1e-9) return "stop";
    char text[48];
    if (c.drive)
        std::snprintf(text, sizeof text, "drive, turn %+.2f", c.differential);
    else
        std::snprintf(text, sizeof text, "turn %+.2f", c.differential);
    return text;
}

// The supervisor's causes that hold, as the window's typed faults (the E-STOP is a state, not a
// fault): tracking names the lost robots, placement names each robot and the cell it belongs in.
std::vector<RunCauseNotice> rigFaults(const rig::RigTrialSupervisor& s) {
    std::vector<RunCauseNotice> faults;
    for (const rig::PauseCause c : s.causes()) {
        const std::optional<RunCause> cause = runCauseOf(c);
        if (!cause || !isRigFault(*cause)) continue;
        switch (*cause) {
        case RunCause::TrackingLost: {
            std::string who = s.lostRobots().size() == 1 ? "robot " : "robots ";
            for (std::size_t i = 0; i < s.lostRobots().size(); ++i)
                who += (i ? ", " : "") + std::to_string(s.lostRobots()[i] + 1);
            faults.push_back({*cause, s.lostRobots().empty() ? "" : who});
            break;
        }
        case RunCause::Placement: {
            std::string lines = s.placementAfterOutage()
                                    ? "Before the trial goes on, put each robot back where its "
                                      "agent believes it is (the cells ringed on the arena, as "
                                      "(row, column) from the top left): "
                                    : "Resumed: put each robot in the cell ringed on the arena "
                                      "(row, column from the top left): ";
            for (std::size_t i = 0; i < s.misplaced().size(); ++i)
                lines += (i ? "; " : "") + s.misplaced()[i];
            faults.push_back({*cause, lines});
            break;
        }
        default:
            faults.push_back({*cause, {}});
            break;
        }
    }
    return faults;
}

// Drops "tracking lost" when the camera is gone (the same cause: nothing to track) and lists the
// camera instead, first.
void markCameraGone(TeamSnapshot& snap, const std::string& detail) {
    std::erase_if(snap.faults,
                  [](const RunCauseNotice& f) { return f.cause == RunCause::TrackingLost; });
    snap.faults.insert(snap.faults.begin(), RunCauseNotice{RunCause::CameraGone, detail});
}

// A picture of the rig's team for the views (copy-on-publish, as the grid engine's).
std::shared_ptr<TeamSnapshot> rigSnapshot(const RigSetup& setup, const rig::RigTrialSupervisor& s,
                                          EngineState state, int run,
                                          const std::vector<std::optional<GroundPose>>& lastSeen,
                                          const std::vector<std::optional<GroundPose>>& seenNow,
                                          const std::vector<DriveCommand>& commands, bool linkUp) {
    auto snap = std::make_shared<TeamSnapshot>();
    snap->maze = s.maze();
    snap->mode = setup.trial.config.mode;
    snap->state = state;
    snap->run = run;
    snap->tick = s.ticks();
    snap->rig = true;
    snap->faults = rigFaults(s);
    int id = 0;
    for (const RobotRun& robot : s.robots()) {
        RobotSnapshot r;
        const std::size_t i = static_cast<std::size_t>(id);
        r.id = ++id;
        copyAgentTables(r, robot.agent);
        if (robot.finished) r.target.reset();
        r.trial = std::min(robot.trial, setup.trial.config.trials);
        r.legSteps = robot.legSteps;
        r.legDeadlocks = robot.legDeadlocks;
        r.finished = robot.finished;
        if (i < lastSeen.size() && lastSeen[i]) {
            r.groundPose = lastSeen[i];
            r.heading = lastSeen[i]->heading;
        }
        r.tracked = i < seenNow.size() && seenNow[i].has_value();
        r.linkUp = linkUp;
        r.lastCommand = i < commands.size() ? commandText(commands[i]) : std::string("stop");
        r.planningPerSecond = s.planningRate(id - 1);
        r.drivingTo = s.drivingTo(id - 1);
        snap->robots.push_back(std::move(r));
    }
    return snap;
}

QString writeCalibration(const QString& dir, int run, const QByteArray& json) {
    if (json.isEmpty() || dir.isEmpty()) return {};
    QSaveFile f(QDir(dir).filePath(QStringLiteral("run-%1-calibration.json").arg(run)));
    if (!f.open(QIODevice::WriteOnly) || f.write(json) != json.size() || !f.commit())
        return QObject::tr("%1: cannot write: %2").arg(f.fileName(), f.errorString());
    return {};
}

} // namespace coopdyna
