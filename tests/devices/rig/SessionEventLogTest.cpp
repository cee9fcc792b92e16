// events.log's lines (files/SessionEventLog.h): each event and cause has one stable key, a line
// reads back as it was written, anything else is refused naming the line.
#include "files/SessionEventLog.h"

#include "rig/RigTrialSupervisor.h"

#include <QFile>
#include <QTemporaryDir>
#include <gtest/gtest.h>
#include <set>
#include <string>

using namespace coopdyna;

TEST(SessionEventLog, EveryCauseAndEventHasItsOwnKeyAndReadsBack) {
    std::set<std::string> keys;
    for (const RunCause c : kAllRunCauses) {
        EXPECT_TRUE(keys.insert(runCauseKey(c)).second) << runCauseKey(c);
        EXPECT_EQ(runCauseFromKey(runCauseKey(c)), c);
    }
    EXPECT_EQ(runCauseFromKey("radio link lost"), std::nullopt);
    keys.clear();
    for (const SessionEventType t : kAllSessionEventTypes) {
        EXPECT_TRUE(keys.insert(sessionEventKey(t)).second) << sessionEventKey(t);
        EXPECT_EQ(sessionEventFromKey(sessionEventKey(t)), t);
    }
    // The keys the docs promise (docs/gui.md, "Recording") stay what they are.
    EXPECT_STREQ(runCauseKey(RunCause::LinkLost), "link-lost");
    EXPECT_STREQ(runCauseKey(RunCause::CameraGone), "camera-gone");
    EXPECT_STREQ(runCauseKey(RunCause::OperatorPause), "operator-pause");
    EXPECT_STREQ(runCauseKey(RunCause::HardwarePause), "hardware-pause");
    EXPECT_STREQ(runCauseKey(RunCause::EmergencyStop), "estop");
}

TEST(SessionEventLog, TheRigsPauseCausesMapOntoTheRunsCauses) {
    EXPECT_EQ(rig::runCauseOf(rig::PauseCause::None), std::nullopt);
    EXPECT_EQ(rig::runCauseOf(rig::PauseCause::EmergencyStop), RunCause::EmergencyStop);
    EXPECT_EQ(rig::runCauseOf(rig::PauseCause::LinkLost), RunCause::LinkLost);
    EXPECT_EQ(rig::runCauseOf(rig::PauseCause::TrackingLost), RunCause::TrackingLost);
    EXPECT_EQ(rig::runCauseOf(rig::PauseCause::Placement), RunCause::Placement);
    for (const auto c :
         {rig::PauseCause::LinkLost, rig::PauseCause::TrackingLost, rig::PauseCause::Placement})
        EXPECT_TRUE(isRigFault(*rig::runCauseOf(c)));
    EXPECT_FALSE(isRigFault(RunCause::EmergencyStop));
}

TEST(SessionEventLog, ALineReadsBackAsItWasWritten) {
    SessionEvent e = sessionEvent(SessionEventType::Paused, RunCause::LinkLost,
                                  QStringLiteral("rig paused: radio link lost | the port: gone"));
    e.with("decision", 12).with("port", QStringLiteral("/dev/pts/3 (gone)"));
    const QString text = formatSessionEvent(e);
    EXPECT_EQ(text.toStdString(), "paused cause=link-lost decision=12 port=/dev/pts/3_(gone) | "
                                  "rig paused: radio link lost | the port: gone");
    const std::optional<SessionEventLine> line =
        parseSessionEventLine(QStringLiteral("2026-12-18T10:42:03.123Z ") + text);
    ASSERT_TRUE(line);
    EXPECT_EQ(line->time, QDateTime::fromString("2026-12-18T10:42:03.123Z", Qt::ISODateWithMs));
    EXPECT_EQ(line->event.type, SessionEventType::Paused);
    EXPECT_EQ(line->event.cause, RunCause::LinkLost);
    EXPECT_EQ(line->event.field("decision"), QStringLiteral("12"));
    EXPECT_EQ(line->event.field("port"), QStringLiteral("/dev/pts/3_(gone)"));
    EXPECT_TRUE(line->event.field("tick").isEmpty());
    EXPECT_EQ(line->event.text, e.text); // the operator's text keeps its own '|'
    const std::optional<SessionEvent> bare =
        parseSessionEvent(formatSessionEvent(sessionEvent(SessionEventType::Rig, {}, "rig: sim")));
    ASSERT_TRUE(bare);
    EXPECT_EQ(bare->cause, std::nullopt);
    EXPECT_TRUE(bare->fields.empty());
}

TEST(SessionEventLog, AnythingElseIsRefusedWithTheReason) {
    QString error;
    const auto refused = [&](const char* line) {
        error.clear();
        return !parseSessionEventLine(QString::fromUtf8(line), &error) && !error.isEmpty();
    };
    EXPECT_TRUE(refused("2026-12-18T10:42:03.123Z run 1 started (cooperative)")); // no " | "
    EXPECT_TRUE(refused("2026-12-18T10:42:03.123Z napping cause=link-lost | zzz"));
    EXPECT_TRUE(error.contains("'napping' is not an event")) << error.toStdString();
    EXPECT_TRUE(refused("2026-12-18T10:42:03.123Z paused cause=gremlins | ?"));
    EXPECT_TRUE(error.contains("'gremlins' is not a cause")) << error.toStdString();
    EXPECT_TRUE(refused("2026-12-18T10:42:03.123Z paused tick | ?"));
    EXPECT_TRUE(refused("yesterday paused | ?"));
    EXPECT_TRUE(refused("2026-12-18T10:42:03.123 paused | local time")); // not UTC
}

TEST(SessionEventLog, APauseChangeSaysWhatHeldTheRobots) {
    std::optional<RunCause> held;
    SessionEvent e = pauseChangeEvent(RunCause::CameraGone, held, "camera gone");
    EXPECT_EQ(e.type, SessionEventType::Paused);
    EXPECT_EQ(e.cause, RunCause::CameraGone);
    e = pauseChangeEvent(RunCause::LinkLost, held, "link lost"); // the more urgent one now
    EXPECT_EQ(e.type, SessionEventType::Paused);
    EXPECT_EQ(e.cause, RunCause::LinkLost);
    e = pauseChangeEvent(std::nullopt, held, "resumed");
    EXPECT_EQ(e.type, SessionEventType::Resumed);
    EXPECT_EQ(e.cause, RunCause::LinkLost);
    EXPECT_EQ(held, std::nullopt);
}

TEST(SessionEventLog, AFileReadsLineByLineAndATornLineIsNamed) {
    QTemporaryDir dir;
    ASSERT_TRUE(dir.isValid());
    const QString path = dir.filePath("events.log");
    QFile f(path);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("2026-12-18T10:42:03.123Z started run=1 | run 1 started\n"
            "2026-12-18T10:42:04.000Z stopped cause=operator-stop tick=3 | stopped at tick 3\n");
    f.flush();
    const std::vector<SessionEventLine> lines = loadSessionEvents(path);
    ASSERT_EQ(lines.size(), 2u);
    EXPECT_EQ(lines[1].event.cause, RunCause::OperatorStop);
    f.write("2026-12-18T10:42:05.000Z paus");
    f.close();
    try {
        loadSessionEvents(path);
        FAIL() << "a torn line was read";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("events.log:3: a torn line"), std::string::npos)
            << e.what();
    }
}
