#include "RunCauseText.h"

#include "TeamSnapshot.h"

#include <QObject>
#include <QStringList>

namespace coopdyna {

QString runCauseTitle(RunCause cause) {
    switch (cause) {
    case RunCause::OperatorPause:
        return QObject::tr("paused by the operator");
    case RunCause::OperatorStop:
        return QObject::tr("stopped by the operator");
    case RunCause::HardwarePause:
        return QObject::tr("stopped: Pause stops a run on the hardware rig");
    case RunCause::EmergencyStop:
        return QObject::tr("E-STOP");
    case RunCause::Finished:
        return QObject::tr("finished");
    case RunCause::LinkLost:
        return QObject::tr("radio link lost");
    case RunCause::CameraGone:
        return QObject::tr("camera gone");
    case RunCause::TrackingLost:
        return QObject::tr("tracking lost");
    case RunCause::Placement:
        return QObject::tr("place the robots");
    case RunCause::Setup:
        return QObject::tr("cannot start");
    case RunCause::Resume:
        return QObject::tr("cannot resume");
    case RunCause::Recording:
        return QObject::tr("recording failed");
    }
    return QStringLiteral("?");
}

QString runCauseMessage(const RunCauseNotice& notice) {
    const QString detail = QString::fromStdString(notice.detail);
    switch (notice.cause) {
    case RunCause::LinkLost:
        return QObject::tr("Radio link lost%1: the robots are stopped and the trial is paused "
                           "until the link is back")
            .arg(detail.isEmpty() ? QString() : QStringLiteral(" (%1)").arg(detail));
    case RunCause::CameraGone:
        return QObject::tr("Camera gone: %1; the robots are stopped and the trial is paused until "
                           "frames return")
            .arg(detail.isEmpty() ? QObject::tr("no frames") : detail);
    case RunCause::TrackingLost:
        return QObject::tr("Tracking lost: %1 not seen by the camera; the robots are stopped and "
                           "the trial is paused")
            .arg(detail.isEmpty() ? QObject::tr("a robot is") : detail + QObject::tr(" is"));
    case RunCause::Placement:
        return detail.isEmpty() ? QObject::tr("Waiting until every robot stands in its cell")
                                : detail;
    case RunCause::EmergencyStop:
        return QObject::tr("E-STOP: every robot is stopped and the run is held; Release E-STOP… "
                           "continues it from where it stood, Stop (F8) ends it");
    default:
        return runCauseTitle(notice.cause);
    }
}

RunStateText runStateText(EngineState state, std::optional<RunCause> stopCause,
                          const std::vector<RunCauseNotice>& faults) {
    const QString red = QStringLiteral("color:white;background:#c62828;font-weight:bold;");
    const QString amber = QStringLiteral("color:black;background:#ffb300;font-weight:bold;");
    switch (state) {
    case EngineState::Idle:
        return {QObject::tr("ready"), QString(), QObject::tr("No run yet: Start (F5)")};
    case EngineState::Running: {
        if (faults.empty())
            return {QObject::tr("running"), QStringLiteral("color:#1b5e20;font-weight:bold;"),
                    QObject::tr("The trial runs")};
        QStringList why, lines;
        for (const RunCauseNotice& f : faults) {
            why << runCauseTitle(f.cause);
            lines << runCauseMessage(f);
        }
        return {QObject::tr("paused: %1").arg(why.join(QStringLiteral(" + "))), amber,
                lines.join('\n')};
    }
    case EngineState::Paused:
        return {QObject::tr("paused by the operator"), amber,
                QObject::tr("Paused (F6); Start (F5) resumes the trial")};
    case EngineState::Finished:
        return {QObject::tr("finished"), QString(), QObject::tr("Every robot has done its trials")};
    case EngineState::Stopped:
        return {runCauseTitle(stopCause.value_or(RunCause::OperatorStop)), QString(),
                QObject::tr("Start (F5) begins a new run")};
    case EngineState::EmergencyStopped:
        return {QObject::tr("E-STOP: robots stopped"), red,
                runCauseMessage({RunCause::EmergencyStop, {}})};
    }
    return {QStringLiteral("?"), QString(), QString()};
}

} // namespace coopdyna
