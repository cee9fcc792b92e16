#include "cli/LatencyBench.h"

#include "cli/CliSupport.h"
#include "files/MazeFile.h"
#include "radio/PseudoTerminal.h"
#include "radio/RadioCommandScheduler.h"
#include "radio/RadioFrameCodec.h"
#include "radio/RadioLink.h"
#include "rig/HardwareRig.h"
#include "vision/CalibrationFile.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QThread>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace coopdyna::cli {

namespace {

// An open 6x6 floor: the robot drives cell to cell for as long as the bench runs.
constexpr const char* kMaze = "; name: latency bench\n; cell: 0.25\nS.....\n......\n......\n"
                              "......\n......\n.....G\n";

struct Percentiles {
    std::size_t n = 0;
    double median = 0, p99 = 0, max = 0;
};

Percentiles percentiles(std::vector<double> v) {
    Percentiles p;
    p.n = v.size();
    if (v.empty()) return p;
    std::sort(v.begin(), v.end());
    const auto at = [&](double q) {
        return v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - 1)];
    };
    p.median = at(0.5);
    p.p99 = at(0.99);
    p.max = v.back();
    return p;
}

// Runs the owner's (this) thread's events for `ms`, or blocks it in slices of `blockMs` with a
// 10 ms breath of events between them (a UI thread busy with a long repaint, a dialog, a stall).
void spend(double ms, int blockMs) {
    QElapsedTimer clock;
    clock.start();
    while (clock.elapsed() < ms) {
        if (blockMs > 0) QThread::msleep(static_cast<unsigned long>(blockMs));
        const qint64 breathUntil = clock.elapsed() + (blockMs > 0 ? 10 : 50);
        while (clock.elapsed() < breathUntil)
            QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
    }
}

} // namespace

QList<QCommandLineOption> latencyBenchOptions() {
    return {
        {"robotsim", "latency: the coopdyna-robotsim binary (default: next to this one).", "PATH"},
        {"camera-rate", "latency: robotsim's camera frames per second (default 30).", "FPS", "30"},
        {"block-ms",
         "latency: the owner thread's blocks in the blocked phase (default 1000; 0 skips the "
         "phase).",
         "MS", "1000"},
        {"warmup", "latency: seconds before measuring (default 3).", "S", "3"},
        {"engagements", "estop: how many E-STOPs to measure (default 100).", "N", "100"},
    };
}

int runLatencyBench(const QCommandLineParser& p) {
    const double seconds = doubleOption(p, "seconds");
    if (seconds <= 0 || seconds > 3600) throw BadInput("--seconds: must be in (0, 3600]");
    const int baud = static_cast<int>(integerOption(p, "baud", 50, 4000000));
    const int blockMs = static_cast<int>(integerOption(p, "block-ms", 0, 60000));
    const double cameraRate = doubleOption(p, "camera-rate");
    if (cameraRate <= 0 || cameraRate > 240) throw BadInput("--camera-rate: must be in (0, 240]");
    const double warmup = doubleOption(p, "warmup");
    if (warmup < 0 || warmup > 600) throw BadInput("--warmup: must be in [0, 600]");
    const QString robotsim = p.isSet("robotsim")
                                 ? p.value("robotsim")
                                 : QCoreApplication::applicationDirPath() + "/coopdyna-robotsim";
    if (!QFile::exists(robotsim))
        throw BadInput("--robotsim: " + robotsim.toStdString() + " does not exist");

    QTemporaryDir dir;
    if (!dir.isValid()) throw std::runtime_error("cannot make a temporary folder");
    const QString mazePath = dir.filePath("latency.maze");
    {
        QFile f(mazePath);
        if (!f.open(QIODevice::WriteOnly) || f.write(kMaze) < 0)
            throw std::runtime_error("cannot write " + mazePath.toStdString());
    }
    const MazeLoad load = loadMazeFile(mazePath);
    if (!load.maze) throw std::runtime_error(load.error);
    const Maze& maze = *load.maze;
    const QString calibrationPath = dir.filePath("calibration.json");
    QProcess sim;
    sim.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    sim.start(robotsim, {"--maze", mazePath, "--robots", "1", "--baud", QString::number(baud),
                         "--http-port", "0", "--camera-rate", QString::number(cameraRate),
                         "--write-calibration", calibrationPath, "--exit-with-parent"});
    QString serial, camera;
    QElapsedTimer clock;
    clock.start();
    while ((serial.isEmpty() || camera.isEmpty()) && clock.elapsed() < 10000) {
        if (!sim.canReadLine()) sim.waitForReadyRead(50);
        while (sim.canReadLine()) {
            const QString line = QString::fromUtf8(sim.readLine()).trimmed();
            if (line.startsWith("serial: ")) serial = line.mid(8);
            if (line.startsWith("camera: ")) camera = line.mid(8);
        }
    }
    if (serial.isEmpty() || camera.isEmpty())
        throw std::runtime_error("coopdyna-robotsim did not print its serial and camera lines");
    const CalibrationLoad calibration = loadCalibrationFile(calibrationPath);
    if (!calibration.calibration) throw std::runtime_error(calibration.error);

    rig::HardwareRigSettings settings;
    settings.camera = camera;
    settings.serial = serial;
    settings.baud = baud;
    settings.displayFps = 0;
    auto owned = std::make_unique<rig::HardwareRig>(settings);
    rig::HardwareRig& hardware = *owned;
    ExperimentConfig config;
    config.mode = ExperimentMode::Symmetric;
    config.robots = 1;
    config.trials = 1000; // never finishes while the bench runs
    const QString problem = hardware.startTrial(
        std::make_unique<rig::RigTrialSupervisor>(maze, config, ControllerParameters{}, 1),
        calibration.calibration->groundMap());
    if (!problem.isEmpty()) throw std::runtime_error(problem.toStdString());
    // Until the camera's frames are tracked and their commands reach the wire; then the warm-up.
    clock.restart();
    while (hardware.takeLatencySamples().empty() && clock.elapsed() < 20000)
        spend(100, 0);
    if (clock.elapsed() >= 20000)
        throw std::runtime_error("no command computed from a camera frame reached the radio");
    spend(warmup * 1000, 0);

    const double frameMs = radio::airtime(radio::frameSize(1), baud) * 1000.0;
    std::printf("control loop on coopdyna-robotsim: camera %.0f fps (MJPEG over HTTP, 640x480), "
                "control %.0f Hz, radio %d baud (one frame %.1f ms)\n",
                cameraRate, settings.controlRate, baud, frameMs);
    std::printf("from a frame's capture (decoded by the capture thread) to the first radio frame "
                "written to the pty with commands computed from it\n");
    std::printf("goal: median <= one camera frame period + one radio frame = %.1f ms\n",
                1000.0 / cameraRate + frameMs);
    const auto phase = [&](const char* name, int block) {
        hardware.takeLatencySamples();
        const long tracked0 = hardware.framesTracked();
        QElapsedTimer t;
        t.start();
        spend(seconds * 1000, block);
        const double s = t.elapsed() / 1000.0;
        const Percentiles r = percentiles(hardware.takeLatencySamples());
        std::printf("%s: %.1f s, tracked %.1f fps, %zu samples, median %.1f ms, p99 %.1f ms, max "
                    "%.1f ms\n",
                    name, s, (hardware.framesTracked() - tracked0) / s, r.n, r.median, r.p99,
                    r.max);
        return r;
    };
    const Percentiles idle = phase("idle", 0);
    Percentiles blocked;
    if (blockMs > 0) blocked = phase("owner thread blocked", blockMs);
    std::printf("latency_median_ms: %.1f\nlatency_p99_ms: %.1f\n", idle.median, idle.p99);
    if (blockMs > 0)
        std::printf("blocked_latency_median_ms: %.1f\nblocked_latency_p99_ms: %.1f\n",
                    blocked.median, blocked.p99);
    owned.reset(); // the robot gets stop, the camera closes; then the simulator ends
    sim.terminate();
    sim.waitForFinished(3000);
    return idle.n > 0 ? kExitOk : kExitFailure;
}

int runEmergencyStopBench(const QCommandLineParser& p) {
    const int baud = static_cast<int>(integerOption(p, "baud", 50, 4000000));
    const int robots = static_cast<int>(integerOption(p, "robots", 1, radio::kMaxRobots));
    const int engagements = static_cast<int>(integerOption(p, "engagements", 1, 100000));
    radio::PseudoTerminal pty;
    radio::RadioLink link(radio::RadioLinkSettings{
        .portName = QString::fromStdString(pty.slavePath()), .baud = baud, .robots = robots});
    link.connectToPort();
    QElapsedTimer clock;
    clock.start();
    while (!link.isConnected() && clock.elapsed() < 5000)
        QThread::msleep(1);
    if (!link.isConnected()) throw std::runtime_error("the radio did not open the pty");
    using Clock = std::chrono::steady_clock;
    const std::vector<DriveCommand> drive(static_cast<std::size_t>(robots), {true, 0.1});
    std::size_t round = 0; // bytes of one round of frames
    for (int first = 0; first < robots; first += radio::kRobotsPerFrame)
        round += radio::frameSize(std::min(radio::kRobotsPerFrame, robots - first));
    const double frameMs =
        radio::airtime(radio::frameSize(std::min(robots, radio::kRobotsPerFrame)), baud) * 1000.0;
    std::vector<double> written;
    for (int i = 0; i < engagements; ++i) {
        link.setEmergencyStop(false);
        link.setCommands(drive);
        // Two rounds of drive frames on the air, then a different phase of the pacer each time.
        const double settleMs =
            2.0 * radio::airtime(round, baud) * 1000.0 + 3.0 + (7 * i) % 23 * frameMs / 23.0;
        const Clock::time_point until =
            Clock::now() + std::chrono::microseconds(static_cast<long long>(settleMs * 1000));
        while (Clock::now() < until) {
            static_cast<void>(pty.readAvailable()); // the robots' side keeps reading
            QThread::usleep(500);
        }
        const Clock::time_point engaged = Clock::now();
        link.setEmergencyStop(true);
        std::optional<Clock::time_point> at;
        while (!(at = link.emergencyStopWrittenAt()) || *at < engaged) {
            if (Clock::now() - engaged > std::chrono::seconds(5))
                throw std::runtime_error("the stop frame was not written within 5 s");
            QThread::usleep(100);
        }
        written.push_back(std::chrono::duration<double, std::milli>(*at - engaged).count());
    }
    const Percentiles r = percentiles(written);
    std::printf("E-STOP on the serial worker, pty pair: %d baud 8N1, %d robot%s, frame %.1f ms of "
                "airtime, %d engagements at different phases of the pacer\n",
                baud, robots, robots == 1 ? "" : "s", frameMs, engagements);
    std::printf("from setEmergencyStop(true) to its first stop frame handed to the port "
                "(write(2) on the radio thread)\n");
    std::printf("goal: median <= one frame time = %.1f ms\n", frameMs);
    std::printf("estop_median_ms: %.2f\nestop_p99_ms: %.2f\nestop_max_ms: %.2f\n", r.median, r.p99,
                r.max);
    return kExitOk;
}

} // namespace coopdyna::cli
