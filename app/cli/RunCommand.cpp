#include "cli/RunCommand.h"

#include "cli/CliSupport.h"
#include "cli/LearnerOptions.h"
#include "cli/RunCheckpoint.h"
#include "experiment/Checkpoint.h"
#include "experiment/TrialStatistics.h"
#include "files/LegsCsv.h"
#include "files/MazeFile.h"
#include "files/RecordingFile.h"
#include "files/SessionEventLog.h"
#include "files/SessionRecorder.h"
#include "radio/RadioFrameCodec.h"
#include "rig/CameraPoseSource.h"
#include "rig/HardwareRig.h"
#include "rig/RigConfigFile.h"
#include "rig/RigRecording.h"
#include "rig/RigTrialSupervisor.h"
#include "rig/SimulatedRig.h"
#include "vision/CalibrationFile.h"
#include "vision/RobotMarkerConfig.h"

#include <QEventLoop>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTimer>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <functional>
#include <memory>

namespace coopdyna::cli {

namespace {

// One row per finished leg, flushed at once so that a stopped rig loses no finished leg.
class LegCsv {
public:
    // `append`: a resumed run's CSV, cut to the rows its checkpoint counts, goes on.
    LegCsv(const QString& path, bool append) : file_(path) {
        const QIODevice::OpenMode mode =
            append ? QIODevice::WriteOnly | QIODevice::Append | QIODevice::Text
                   : QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text;
        if (!file_.open(mode))
            throw BadInput(path.toStdString() +
                           ": cannot write: " + file_.errorString().toStdString());
        if (!append) write(kLegsCsvHeader);
    }
    void add(const LegRecord& l) { write(legsCsvRow(l)); }

private:
    void write(const std::string& line) {
        file_.write(line.data(), static_cast<qint64>(line.size()));
        file_.write("\n", 1);
        file_.flush();
    }
    QFile file_;
};

void printTable(const TrialStatistics& stats, int robots, int trials) {
    std::printf("trial");
    for (int r = 1; r <= robots; ++r)
        std::printf("\trobot%d_steps\trobot%d_deadlocks", r, r);
    std::printf("\n");
    for (int t = 1; t <= trials; ++t) {
        std::printf("%d", t);
        for (int r = 1; r <= robots; ++r) {
            const TrialSummary s = stats.summary(r, t);
            if (s.runs)
                std::printf("\t%.1f\t%.1f", s.meanSteps, s.meanDeadlocks);
            else
                std::printf("\t-\t-");
        }
        std::printf("\n");
    }
}

// "rig: paused cause=link-lost t=3.2 | radio link lost": an event as events.log has it, on stderr.
void logRigEvent(const SessionEvent& event) {
    std::fprintf(stderr, "rig: %s\n", qPrintable(formatSessionEvent(event)));
}

// The hardware rig (rig::HardwareRig, as the GUI's): a real camera (or coopdyna-robotsim's MJPEG)
// tracked on the rig's tracking thread, the supervisor on its engine thread, the radio worker on
// its own; this (main) thread only prints and waits.
bool runHardware(const QCommandLineParser& p, const Maze& maze, const ExperimentConfig& config,
                 const rig::RobotsConfig& robotsConfig, const RobotMarkerConfig& markers, int baud,
                 double maxSeconds, const std::function<void(const LegRecord&)>& onLeg) {
    const CalibrationLoad calibration = loadCalibrationFile(p.value("calibration"));
    if (!calibration.calibration) throw BadInput(calibration.error);
    if (static_cast<int>(markers.robots.size()) < config.robots)
        throw BadInput("--robots " + std::to_string(config.robots) +
                       ": the markers describe only " + std::to_string(markers.robots.size()) +
                       " robots");
    rig::HardwareRigSettings settings;
    settings.camera = p.value("camera");
    settings.serial = p.value("serial");
    settings.baud = baud;
    settings.markers = markers;
    settings.displayFps = 0; // nothing to show
    // A pose older than half a second is lost: the trial pauses (section 3.3 ran at about 5 Hz).
    settings.staleAfter = 0.5;
    rig::HardwareRig hardware(settings);
    // The keys of the session's events.log (files/SessionEventLog.h), as the window records them.
    QObject::connect(&hardware, &rig::HardwareRig::cameraError, &hardware,
                     [](const QString& message) {
                         logRigEvent(sessionEvent(SessionEventType::Fault, RunCause::CameraGone,
                                                  QStringLiteral("camera: ") + message));
                     });
    QObject::connect(
        &hardware, &rig::HardwareRig::radioError, &hardware, [](const QString& message) {
            logRigEvent(sessionEvent(SessionEventType::Fault, RunCause::LinkLost, message));
        });
    QEventLoop loop;
    bool finished = false;
    QObject::connect(&hardware, &rig::HardwareRig::legEnded, &loop,
                     [&](const LegRecord& leg) { onLeg(leg); });
    // The cause comes first, then its text ("running" when the pause ends; else the cause, naming
    // lost robots or the camera, or the robots still to be placed).
    rig::PauseCause pause = rig::PauseCause::None;
    std::optional<RunCause> held;
    QObject::connect(&hardware, &rig::HardwareRig::pauseChanged, &loop,
                     [&](rig::PauseCause cause) { pause = cause; });
    QObject::connect(&hardware, &rig::HardwareRig::pauseReported, &loop,
                     [&](const QString& reason) {
                         logRigEvent(pauseChangeEvent(
                             rig::runCauseOf(pause), held,
                             pause == rig::PauseCause::None ? QStringLiteral("resumed") : reason));
                     });
    QObject::connect(&hardware, &rig::HardwareRig::finished, &loop, [&] {
        finished = true;
        loop.quit();
    });
    const QString problem = hardware.startTrial(
        std::make_unique<rig::RigTrialSupervisor>(maze, config, robotsConfig.controller, 1),
        calibration.calibration->groundMap());
    if (!problem.isEmpty()) throw BadInput(problem.toStdString());
    QTimer::singleShot(static_cast<int>(std::min(maxSeconds * 1000.0, 2.0e9)), &loop,
                       &QEventLoop::quit);
    loop.exec();
    return finished;
}

double percentile(std::vector<double> v, double q) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const auto i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    return v[std::min(v.size() - 1, i == 0 ? 0 : i - 1)];
}

std::string millis(const std::vector<double>& v) {
    char text[96];
    std::snprintf(text, sizeof text, "median %.3f p99 %.3f max %.3f ms", 1e3 * percentile(v, 0.5),
                  1e3 * percentile(v, 0.99), 1e3 * percentile(v, 1.0));
    return text;
}

// `--timing` (and every `--planning auto` run): how long the decisions waited, in wall time
// (docs/rig.md, "Planning that fills the drive time"), and each robot's planning.
void printTiming(const rig::RigTrialSupervisor& supervisor) {
    const rig::DecisionTiming& t = supervisor.decisionTiming();
    std::printf("decisions timed: %zu (wall time from due to issued)\n", t.dueToIssued.size());
    std::printf("decision due->issued: %s\n", millis(t.dueToIssued).c_str());
    std::printf("decision work: %s\n", millis(t.work).c_str());
    std::printf("planning stop wait: %s\n", millis(t.stopWait).c_str());
    if (supervisor.autoPlanning()) {
        std::printf("planning shadow copy: %s\n", millis(t.copy).c_str());
        std::printf(
            "planning intervals: %ld, swapped in %ld, discarded %ld (%ld steps; the "
            "thread not parked within %.3f ms)\n",
            t.intervals, t.swapped, t.discarded, t.discardedSteps,
            std::chrono::duration<double, std::milli>(supervisor.planningSwapBound()).count());
    }
    const auto asDoubles = [](const std::vector<long>& v) {
        return std::vector<double>(v.begin(), v.end());
    };
    for (std::size_t r = 0; r < t.stepsPerRealStep.size(); ++r) {
        const std::vector<double> steps = asDoubles(t.stepsPerRealStep[r]);
        const std::vector<double> after = asDoubles(t.stepsAfterLearning[r]);
        std::printf("robot %zu planning: %.0f steps/s, per real step min %.0f median %.0f max "
                    "%.0f, of which after the learning median %.0f max %.0f\n",
                    r + 1, supervisor.planningRate(static_cast<int>(r)),
                    steps.empty() ? 0.0 : *std::min_element(steps.begin(), steps.end()),
                    percentile(steps, 0.5), percentile(steps, 1.0), percentile(after, 0.5),
                    percentile(after, 1.0));
    }
}

} // namespace

int runRigCommand(const QStringList& args) {
    QCommandLineParser p;
    p.setApplicationDescription(
        "Runs trials on the closed-loop rig: each real step is a drive to the "
        "chosen cell (paper, sections 3.2 and 3.4).");
    p.addHelpOption();
    p.addOptions({
        {"rig", "sim (in-process simulated rig, default) or hardware.", "RIG", "sim"},
        {"maze", "The .maze file.", "FILE"},
        {"mode", "symmetric or cooperative (default cooperative).", "MODE", "cooperative"},
        {"robots", "Number of robots (cooperative mode; default 2).", "N", "2"},
        {"trials", "Trials per robot (default 1).", "T", "1"},
        {"planning-steps", "Hypothetical steps K per real step (default 100).", "K", "100"},
        {"seed", "Seed of the learners and of the simulated rig (default 1).", "S", "1"},
        {"max-steps", "Steps after which a leg ends the robot's run (default 100000).", "M",
         "100000"},
        {"camera", "hardware: the camera (device number, file or URL).", "SRC"},
        {"calibration", "hardware: the camera calibration file.", "FILE"},
        {"robots-config",
         "robots.json: markers (the tracker's format), robot physics and controller "
         "settings.",
         "FILE"},
        {"serial", "hardware: the radio's serial port.", "PORT"},
        {"baud", "Radio link speed, 8N1 (default 1200).", "B", "1200"},
        {"poses",
         "sim: camera (the simulated camera and the colour tracker, default) or truth "
         "(true poses plus small noise).",
         "SOURCE", "camera"},
        {"time-scale", "sim: rig seconds per wall second; 0 runs as fast as possible (default 1).",
         "X", "1"},
        {"max-seconds", "Give up after this much rig time (hardware: wall time; default 36000).",
         "SECONDS", "36000"},
        {"csv", "Write one row per leg to FILE (the columns of `experiment`).", "FILE"},
        {"checkpoint",
         "sim: keep FILE a checkpoint of the run (crash-safe, as experiment's): after every leg, "
         "every 25 decisions and at the end, each time no robot is driving; needs --csv.",
         "FILE"},
        {"resume",
         "sim: continue the run saved in FILE (give the same other options) from its decision, "
         "each robot put in its checkpoint cell; keeps writing FILE; needs --csv.",
         "FILE"},
        {"kill-at-decision",
         "Test hook: once decision N is done and no robot drives, write the checkpoint and end "
         "the process with SIGKILL, as a kill -9 then would.",
         "N"},
        {"record",
         "sim: record the session into folder DIR as the window does (run-1.maze, its "
         "parameters, legs.csv, events.log, recording.log with every decision, the poses and "
         "checkpoints; docs/recording.md), for `replay`.",
         "DIR"},
        {"timing",
         "sim: print the decisions' timing (due to issued, in wall time) and each robot's "
         "planning rate (always with --planning auto)."},
    });
    p.addOptions(learnerOptions());
    parseOrThrow(p, args);
    if (p.isSet("help")) {
        printHelp(p, "run");
        return kExitOk;
    }
    const QString rigName = p.value("rig");
    if (rigName != "sim" && rigName != "hardware")
        throw BadInput("--rig: '" + rigName.toStdString() + "' is not sim or hardware");
    if (!p.isSet("maze")) throw BadInput("--maze FILE is required");

    ExperimentConfig config;
    const auto mode = modeFromName(p.value("mode").toStdString());
    if (!mode || *mode == ExperimentMode::Dyna)
        throw BadInput("--mode: '" + p.value("mode").toStdString() +
                       "' is not symmetric or cooperative (classic Dyna puts the robot back home, "
                       "which a real arena cannot)");
    config.mode = *mode;
    config.robots = static_cast<int>(integerOption(p, "robots", 1, 64));
    if (config.mode != ExperimentMode::Cooperative && !p.isSet("robots")) config.robots = 1;
    config.trials = static_cast<int>(integerOption(p, "trials", 1, 1000000));
    applyLearnerOptions(p, config);
    config.params.planningSteps = static_cast<int>(integerOption(p, "planning-steps", 0, 1000000));
    if (!p.isSet("planning-cap")) // the default cap never undercuts a large K
        config.planningCap = std::max<long>(config.planningCap, config.params.planningSteps);
    config.seed = unsignedOption(p, "seed");
    config.maxSteps = static_cast<int>(integerOption(p, "max-steps", 1, 1000000000));
    if (auto problem = validate(config)) throw BadInput(*problem);
    const int baud = static_cast<int>(integerOption(p, "baud", 50, 4000000));
    const double timeScale = doubleOption(p, "time-scale");
    if (timeScale < 0) throw BadInput("--time-scale: must be 0 (as fast as possible) or positive");
    const double maxSeconds = doubleOption(p, "max-seconds");
    if (maxSeconds <= 0) throw BadInput("--max-seconds: must be positive");

    const QString poseSource = p.value("poses");
    if (poseSource != "camera" && poseSource != "truth")
        throw BadInput("--poses: '" + poseSource.toStdString() + "' is not camera or truth");
    rig::RobotsConfig robotsConfig;
    RobotMarkerConfig markers = defaultRobotMarkerConfig();
    if (p.isSet("robots-config")) {
        // One read of the file (the input limit applies): physics, controller and, when the same
        // robots.json carries them, the markers (the vision helper's format).
        const rig::RobotsFileLoad load = rig::loadRobotsFile(p.value("robots-config"));
        if (!load.config) throw BadInput(load.error.toStdString());
        robotsConfig = *load.config;
        if (load.markers) markers = *load.markers;
    }
    if (rigName == "sim" && poseSource == "camera" &&
        static_cast<int>(markers.robots.size()) < config.robots)
        throw BadInput("--robots " + std::to_string(config.robots) + ": the markers (" +
                       (p.isSet("robots-config") ? p.value("robots-config").toStdString()
                                                 : std::string("defaults")) +
                       ") describe only " + std::to_string(markers.robots.size()) +
                       " robots; add markers or use --poses truth");
    const MazeLoad load = loadMazeFile(p.value("maze"));
    if (!load.maze) throw BadInput(load.error);
    const Maze& maze = *load.maze;
    if (static_cast<int>(robotHomes(maze, config.robots).size()) != config.robots)
        throw BadInput(p.value("maze").toStdString() + ": no room for " +
                       std::to_string(config.robots) + " robots");

    // Crash safety (sim): the same checkpoint file as experiment's, the team's text written when no
    // robot drives (RigTrialSupervisor::betweenSteps), the options that decide the run checked.
    const bool checkpointing = p.isSet("checkpoint") || p.isSet("resume");
    if (checkpointing && rigName != "sim")
        throw BadInput("--checkpoint and --resume: on the simulated rig only (the hardware rig's "
                       "sessions resume in the GUI: coopdyna --resume SESSION)");
    if (checkpointing && !p.isSet("csv"))
        throw BadInput("--checkpoint and --resume need --csv (a resumed run keeps its rows)");
    const QString checkpointPath = checkpointFile(p);
    const std::string options =
        decidingOptions(p, {"checkpoint", "resume", "kill-at-decision", "time-scale", "max-seconds",
                            "timing", "record"});
    if (p.isSet("record") && rigName != "sim")
        throw BadInput("--record: on the simulated rig only (the window records hardware "
                       "sessions)");
    std::optional<long> killAt;
    if (p.isSet("kill-at-decision")) {
        if (!checkpointing) throw BadInput("--kill-at-decision needs --checkpoint or --resume");
        killAt = integerOption(p, "kill-at-decision", 0, 1L << 40);
    }
    const std::optional<ExperimentCheckpoint> resumeFrom = resumedCheckpoint(p, options);
    std::vector<LegRecord> keptLegs;
    if (resumeFrom) keptLegs = keepCsvRows(p.value("csv"), resumeFrom->csvRows);

    // Every robot must hear its command before its link-loss stop (docs/radio-protocol.md).
    if (const std::string problem = radio::teamRoundProblem(config.robots, baud); !problem.empty())
        throw BadInput("--robots: " + problem);

    std::unique_ptr<LegCsv> csv;
    if (p.isSet("csv")) csv = std::make_unique<LegCsv>(p.value("csv"), resumeFrom.has_value());
    long csvRows = resumeFrom ? resumeFrom->csvRows : 0;
    long cappedLegs = resumeFrom ? resumeFrom->cappedLegs : 0;
    TrialStatistics stats;
    for (const LegRecord& leg : keptLegs)
        stats.add(leg);
    auto onLeg = [&](const LegRecord& leg) {
        stats.add(leg);
        if (csv) csv->add(leg);
        ++csvRows;
        if (leg.capped) ++cappedLegs;
        if (leg.capped)
            std::fprintf(stderr,
                         "robot %d trial %d %s leg: reached --max-steps %d; the robot parks\n",
                         leg.robot, leg.trial, legName(leg.leg), config.maxSteps);
    };

    if (rigName == "hardware") {
        for (const char* needed : {"camera", "calibration", "serial"})
            if (!p.isSet(needed) || p.value(needed).isEmpty())
                throw BadInput(std::string("--rig hardware needs --") + needed);
        const bool done =
            runHardware(p, maze, config, robotsConfig, markers, baud, maxSeconds, onLeg);
        std::printf("rig hardware, camera %s, radio %s at %d baud, maze %s, mode %s, planner %s, "
                    "%d robot%s, "
                    "%d trial%s\n",
                    qPrintable(p.value("camera")), qPrintable(p.value("serial")), baud,
                    qPrintable(p.value("maze")), modeName(config.mode),
                    config.params.planner.c_str(), config.robots, config.robots == 1 ? "" : "s",
                    config.trials, config.trials == 1 ? "" : "s");
        std::printf("rules: %s\n", describeRules(resolvedRules(config, maze)).c_str());
        printTable(stats, config.robots, config.trials);
        if (!done) {
            std::fprintf(stderr, "rig: the trials did not finish within --max-seconds %.0f\n",
                         maxSeconds);
            return kExitFailure;
        }
        return kExitOk;
    }

    rig::RigTrialSupervisor supervisor(maze, config, robotsConfig.controller, 1);
    std::vector<Cell> starts = supervisor.homes();
    if (resumeFrom) {
        try {
            supervisor.restore(resumeFrom->executor,
                               checkpointPath.toStdString() + " (from line 6)", false);
        } catch (const CheckpointError& e) {
            throw BadInput(e.what());
        }
        // The simulated rig puts every robot in its checkpoint cell.
        for (std::size_t r = 0; r < starts.size(); ++r)
            starts[r] = supervisor.team().robots()[r].agent.position();
        logRigEvent(sessionEvent(SessionEventType::SessionResumed, std::nullopt,
                                 QStringLiteral("resumed from %1 at decision %2 (%3 keeps %4 rows)")
                                     .arg(checkpointPath)
                                     .arg(supervisor.ticks())
                                     .arg(p.value("csv"))
                                     .arg(resumeFrom->csvRows))
                        .with("decision", static_cast<long long>(supervisor.ticks()))
                        .with("rows", static_cast<long long>(resumeFrom->csvRows)));
    }
    // --record: the session folder, and the recording fed by the team as it runs.
    std::unique_ptr<SessionRecorder> recorder;
    double rigTime = 0;
    std::shared_ptr<rig::RigRecording> recording;
    const auto recorded = [](const QString& error) {
        if (!error.isEmpty()) throw BadInput(error.toStdString());
    };
    if (p.isSet("record")) {
        recorder = std::make_unique<SessionRecorder>(p.value("record"));
        if (!resumeFrom) recorded(recorder->beginRun(1, maze, config));
        // Decisions and poses are stamped with the rig's time (the simulated rig is made below).
        recording = rig::RigRecording::attach(supervisor, 1, recordingConfigJson(config),
                                              resumeFrom ? &resumeFrom->executor : nullptr,
                                              [&rigTime] { return rigTime; });
    }
    auto flushRecording = [&] {
        if (recording && !recording->empty())
            recorded(recorder->appendRecording(recording->take()));
    };
    long checkpointTicks = -1;
    long checkpointRows = -1;
    auto saveCheckpoint = [&] {
        saveExperimentCheckpoint(
            checkpointPath, {options, 1, csvRows, writeCheckpoint(supervisor.team()), cappedLegs});
        checkpointTicks = supervisor.ticks();
        checkpointRows = csvRows;
    };
    if (checkpointing && !resumeFrom) saveCheckpoint(); // the run's start
    rig::SimulatedRigSettings settings;
    settings.physics = robotsConfig.physics;
    settings.baud = baud;
    settings.seed = config.seed;
    if (poseSource == "camera") settings.trackingRate = 10; // the paper's tracker ran at about 5 Hz
    rig::SimulatedRig rig(maze, starts, settings);
    if (poseSource == "camera") {
        SimulatedCameraOptions camera;
        camera.width = 640;
        camera.height = 480;
        camera.seed = config.seed;
        rig.setPoseSource(
            std::make_unique<rig::SimulatedCameraPoseSource>(rig.arena(), markers, camera));
    }

    supervisor.onLegEnded = [&](const LegRecord& leg) {
        onLeg(leg);
        if (recorder) recorded(recorder->recordLeg(leg));
    };
    std::optional<RunCause> held;
    supervisor.onPauseChanged = [&](rig::PauseCause cause) {
        const QString text = cause == rig::PauseCause::None
                                 ? QStringLiteral("resumed")
                                 : QString::fromStdString(supervisor.pauseReason());
        logRigEvent(pauseChangeEvent(rig::runCauseOf(cause), held, text)
                        .with("t", QString::number(rig.time(), 'f', 1)));
    };
    std::size_t contactsShown = 0;
    const bool done = rig::runOnSimulatedRig(
        rig, supervisor, timeScale, maxSeconds, [&](const rig::SimulatedRig& r) {
            // Every leg, and every kCheckpointDecisions decisions, once no robot drives.
            constexpr long kCheckpointDecisions = 25;
            if (checkpointing && supervisor.betweenSteps() &&
                (csvRows != checkpointRows ||
                 supervisor.ticks() >= checkpointTicks + kCheckpointDecisions)) {
                saveCheckpoint();
            }
            if (killAt && supervisor.ticks() >= *killAt && supervisor.betweenSteps()) {
                saveCheckpoint();
                flushRecording();
                std::fflush(nullptr);
                std::raise(SIGKILL);
            }
            rigTime = r.time();
            if (recording) {
                recording->afterCycle(supervisor, [&r] {
                    std::vector<std::optional<GroundPose>> poses;
                    for (int i = 0; i < r.arena().robotCount(); ++i)
                        poses.emplace_back(r.arena().robot(i).pose());
                    return poses;
                });
                if (recording->recording().encoder().text().size() > 64 * 1024) flushRecording();
            }
            const auto& contacts = r.arena().contacts();
            for (; contactsShown < contacts.size(); ++contactsShown) {
                const auto& c = contacts[contactsShown];
                std::fprintf(stderr, "rig: robot %d touched %s at t=%.1f s\n", c.robot + 1,
                             sim::contactKindName(c.kind), c.time);
            }
        });

    if (checkpointing && supervisor.betweenSteps()) saveCheckpoint(); // where the run stopped
    if (recording) {
        recording->atEnd(supervisor);
        flushRecording();
        if (supervisor.betweenSteps())
            recorded(recorder->writeCheckpoint(1, config, writeCheckpoint(supervisor.team()),
                                               SessionKind::Rig));
        recorded(recorder->recordEvent(
            done ? sessionEvent(SessionEventType::Finished, RunCause::Finished,
                                QStringLiteral("run 1 finished"))
                 : sessionEvent(SessionEventType::Stopped, std::nullopt,
                                QStringLiteral("stopped at decision %1").arg(supervisor.ticks()))));
    }
    std::printf("rig sim (poses: %s), maze %s (%dx%d), mode %s, planner %s, %d robot%s, %d "
                "trial%s, seed %llu, "
                "%d baud\n",
                qPrintable(poseSource), qPrintable(p.value("maze")), maze.rows(), maze.cols(),
                modeName(config.mode), config.params.planner.c_str(), config.robots,
                config.robots == 1 ? "" : "s", config.trials, config.trials == 1 ? "" : "s",
                static_cast<unsigned long long>(config.seed), baud);
    std::printf("rig time %.1f s, %ld decisions, %zu contacts\n", rig.time(), supervisor.ticks(),
                rig.arena().contacts().size());
    std::printf("rules: %s\n", describeRules(resolvedRules(config, maze)).c_str());
    printTable(stats, config.robots, config.trials);
    if (p.isSet("timing") || config.planning == PlanningMode::Auto) printTiming(supervisor);
    if (!done) {
        std::fprintf(stderr, "rig: the trials did not finish within --max-seconds %.0f\n",
                     maxSeconds);
        return kExitFailure;
    }
    return kExitOk;
}

} // namespace coopdyna::cli
