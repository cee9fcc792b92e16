#include "cli/RunCommand.h"

#include "cli/CliSupport.h"
#include "experiment/TrialStatistics.h"
#include "files/MazeFile.h"
#include "rig/CameraPoseSource.h"
#include "rig/RigConfigFile.h"
#include "vision/RobotMarkerConfig.h"
#include "rig/RigTrialSupervisor.h"
#include "rig/SimulatedRig.h"

#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>

#include <cstdio>
#include <memory>

namespace coopdyna::cli {

namespace {

// One row per finished leg, flushed at once so that a stopped rig loses no finished leg.
class LegCsv {
public:
    explicit LegCsv(const QString& path) : file_(path) {
        if (!file_.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text))
            throw BadInput(path.toStdString() + ": cannot write: " + file_.errorString().toStdString());
        write("run,robot,trial,leg,steps,deadlocks");
    }
    void add(const LegRecord& l) {
        write(std::to_string(l.run) + "," + std::to_string(l.robot) + "," + std::to_string(l.trial) + "," +
              legName(l.leg) + "," + std::to_string(l.steps) + "," + std::to_string(l.deadlocks));
    }

private:
    void write(const std::string& line) {
        file_.write(line.data(), static_cast<qint64>(line.size()));
        file_.write("\n", 1);
        file_.flush();
    }
    QFile file_;
};

} // namespace

int runRigCommand(const QStringList& args) {
    QCommandLineParser p;
    p.setApplicationDescription("Runs trials on the closed-loop rig: each real step is a drive to the "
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
        {"max-steps", "Steps after which a leg ends the robot's run (default 100000).", "M", "100000"},
        {"deadlock", "Deadlock rule: yield or random (default yield).", "RULE", "yield"},
        {"camera", "hardware: the camera (device number, file or URL).", "SRC"},
        {"calibration", "hardware: the camera calibration file.", "FILE"},
        {"robots-config", "JSON file with robot physics and controller settings.", "FILE"},
        {"serial", "hardware: the radio's serial port.", "PORT"},
        {"baud", "Radio link speed, 8N1 (default 1200).", "B", "1200"},
        {"poses", "sim: camera (the simulated camera and the colour tracker, default) or truth "
                  "(true poses plus small noise).", "SOURCE", "camera"},
        {"time-scale", "sim: rig seconds per wall second; 0 runs as fast as possible (default 1).", "X", "1"},
        {"max-seconds", "sim: give up after this much rig time (default 36000).", "SECONDS", "36000"},
        {"csv", "Write one row per leg to FILE (the columns of `experiment`).", "FILE"},
    });
    parseOrThrow(p, args);
    if (p.isSet("help")) {
        std::fputs(qPrintable(p.helpText()), stdout);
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
    config.params.planningSteps = static_cast<int>(integerOption(p, "planning-steps", 0, 1000000));
    config.seed = unsignedOption(p, "seed");
    config.maxSteps = static_cast<int>(integerOption(p, "max-steps", 1, 1000000000));
    const auto rule = deadlockRuleFromName(p.value("deadlock").toStdString());
    if (!rule) throw BadInput("--deadlock: '" + p.value("deadlock").toStdString() + "' is not yield or random");
    config.deadlock = *rule;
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
        const rig::RobotsConfigLoad load = rig::loadRobotsConfig(p.value("robots-config"));
        if (!load.config) throw BadInput(load.error.toStdString());
        robotsConfig = *load.config;
        // The same robots.json may carry the markers (the vision helper's format).
        QFile file(p.value("robots-config"));
        if (file.open(QIODevice::ReadOnly) && QJsonDocument::fromJson(file.readAll()).object().contains("robots")) {
            const RobotConfigLoad m = loadRobotMarkerConfig(p.value("robots-config"));
            if (!m.config) throw BadInput(m.error);
            markers = *m.config;
        }
    }
    if (rigName == "sim" && poseSource == "camera" && static_cast<int>(markers.robots.size()) < config.robots)
        throw BadInput("--robots " + std::to_string(config.robots) + ": the markers (" +
                       (p.isSet("robots-config") ? p.value("robots-config").toStdString() : std::string("defaults")) +
                       ") describe only " + std::to_string(markers.robots.size()) +
                       " robots; add markers or use --poses truth");
    const MazeLoad load = loadMazeFile(p.value("maze"));
    if (!load.maze) throw BadInput(load.error);
    const Maze& maze = *load.maze;
    if (static_cast<int>(robotHomes(maze, config.robots).size()) != config.robots)
        throw BadInput(p.value("maze").toStdString() + ": no room for " + std::to_string(config.robots) +
                       " robots");

    if (rigName == "hardware") {
        for (const char* needed : {"camera", "calibration", "serial"})
            if (!p.isSet(needed)) throw BadInput(std::string("--rig hardware needs --") + needed);
        // The radio side exists (radio::RadioLink); the pose source needs the colour tracker.
        throw std::runtime_error("--rig hardware: this build has no camera tracker to feed the rig "
                                 "(issue 4); use --rig sim");
    }

    std::unique_ptr<LegCsv> csv;
    if (p.isSet("csv")) csv = std::make_unique<LegCsv>(p.value("csv"));

    rig::RigTrialSupervisor supervisor(maze, config, robotsConfig.controller, 1);
    rig::SimulatedRigSettings settings;
    settings.physics = robotsConfig.physics;
    settings.baud = baud;
    settings.seed = config.seed;
    if (poseSource == "camera") settings.trackingRate = 10; // the paper's tracker ran at about 5 Hz
    rig::SimulatedRig rig(maze, supervisor.homes(), settings);
    if (poseSource == "camera") {
        SimulatedCameraOptions camera;
        camera.width = 640;
        camera.height = 480;
        camera.seed = config.seed;
        rig.setPoseSource(std::make_unique<rig::SimulatedCameraPoseSource>(rig.arena(), markers, camera));
    }

    TrialStatistics stats;
    supervisor.onLegEnded = [&](const LegRecord& leg) {
        stats.add(leg);
        if (csv) csv->add(leg);
        if (leg.capped)
            std::fprintf(stderr, "robot %d trial %d %s leg: reached --max-steps %d; the robot parks\n",
                         leg.robot, leg.trial, legName(leg.leg), config.maxSteps);
    };
    supervisor.onPauseChanged = [&](rig::PauseCause cause) {
        std::fprintf(stderr, "rig: %s at t=%.1f s\n",
                     cause == rig::PauseCause::None ? "resumed" : rig::pauseCauseName(cause), rig.time());
    };
    std::size_t contactsShown = 0;
    const bool done = rig::runOnSimulatedRig(rig, supervisor, timeScale, maxSeconds, [&](const rig::SimulatedRig& r) {
        const auto& contacts = r.arena().contacts();
        for (; contactsShown < contacts.size(); ++contactsShown) {
            const auto& c = contacts[contactsShown];
            std::fprintf(stderr, "rig: robot %d touched %s at t=%.1f s\n", c.robot + 1,
                         sim::contactKindName(c.kind), c.time);
        }
    });

    std::printf("rig sim (poses: %s), maze %s (%dx%d), mode %s, %d robot%s, %d trial%s, seed %llu, %d baud\n",
                qPrintable(poseSource), qPrintable(p.value("maze")), maze.rows(), maze.cols(), modeName(config.mode), config.robots,
                config.robots == 1 ? "" : "s", config.trials, config.trials == 1 ? "" : "s",
                static_cast<unsigned long long>(config.seed), baud);
    std::printf("rig time %.1f s, %ld decisions, %zu contacts\n", rig.time(), supervisor.ticks(),
                rig.arena().contacts().size());
    std::printf("trial");
    for (int r = 1; r <= config.robots; ++r) std::printf("\trobot%d_steps\trobot%d_deadlocks", r, r);
    std::printf("\n");
    for (int t = 1; t <= config.trials; ++t) {
        std::printf("%d", t);
        for (int r = 1; r <= config.robots; ++r) {
            const TrialSummary s = stats.summary(r, t);
            if (s.runs) std::printf("\t%.1f\t%.1f", s.meanSteps, s.meanDeadlocks);
            else std::printf("\t-\t-");
        }
        std::printf("\n");
    }
    if (!done) {
        std::fprintf(stderr, "rig: the trials did not finish within --max-seconds %.0f\n", maxSeconds);
        return kExitFailure;
    }
    return kExitOk;
}

} // namespace coopdyna::cli
