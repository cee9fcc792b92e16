#include "cli/BenchCommand.h"

#include "cli/CliSupport.h"
#include "cli/LatencyBench.h"
#include "radio/PseudoTerminal.h"
#include "radio/RadioCommandScheduler.h"
#include "radio/RadioFrameCodec.h"
#include "radio/RadioLink.h"
#include "simulation/SimulatedArena.h"
#include "simulation/SimulatedRadioLink.h"

#include <QElapsedTimer>
#include <QEventLoop>
#include <QTimer>
#include <algorithm>
#include <cstdio>

namespace coopdyna::cli {

namespace {

// Commands that change every control cycle, as a controller's would.
std::vector<DriveCommand> teamCommands(int robots, long cycle) {
    std::vector<DriveCommand> team;
    for (int r = 0; r < robots; ++r)
        team.push_back(
            {(cycle + r) % 3 != 0, static_cast<double>((cycle * 7 + r * 13) % 95 - 47) / 47.0});
    return team;
}

struct RateResult {
    std::vector<long> decoded; // per robot
    double seconds = 0;
};

// The simulated link in rig time: the scheduler's pacing, the link at baud/10 bytes per second,
// each robot's own decoder. Deterministic for a seed.
RateResult benchSimulated(int robots, int baud, double seconds, double bitErrorRate) {
    Maze maze(8, 8, 0.25);
    std::vector<GroundPose> starts;
    for (int r = 0; r < robots; ++r)
        starts.push_back(cellCentre({r / 8, r % 8}, 0.25));
    sim::SimulatedArena arena(maze, {}, starts, 1);
    radio::RadioCommandScheduler scheduler(robots, baud);
    sim::SimulatedRadioLink link(baud, bitErrorRate, 2);
    const double dt = 0.001, controlPeriod = 0.02;
    long cycle = 0;
    for (long i = 0; i * dt < seconds; ++i) {
        const double now = i * dt;
        if (now >= cycle * controlPeriod) scheduler.setCommands(teamCommands(robots, cycle++));
        const auto frame = scheduler.takeFrame(now);
        if (!frame.empty()) link.write(frame);
        arena.receive(link.deliver(now));
        arena.step(dt);
    }
    RateResult result;
    result.seconds = seconds;
    for (int r = 0; r < robots; ++r)
        result.decoded.push_back(arena.commandsDecoded(r));
    return result;
}

// The real worker on its own thread writing to a real pty, decoded at the master in wall time.
RateResult benchPty(int robots, int baud, double seconds) {
    radio::PseudoTerminal pty;
    radio::RadioLink link(radio::RadioLinkSettings{
        .portName = QString::fromStdString(pty.slavePath()), .baud = baud, .robots = robots});
    std::vector<radio::RobotRadioReceiver> receivers;
    for (int r = 0; r < robots; ++r)
        receivers.emplace_back(r);
    QEventLoop loop;
    QObject::connect(&link, &radio::RadioLink::errorOccurred, &loop, [&](const QString& message) {
        std::fprintf(stderr, "bench radio: %s\n", qPrintable(message));
        loop.quit();
    });
    QElapsedTimer clock;
    QTimer poll;
    long cycle = 0;
    QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
        if (!link.isConnected()) return;
        const auto bytes = pty.readAvailable();
        if (!clock.isValid()) {
            // Count from here: what the worker wrote before the clock started is dropped.
            clock.start();
            return;
        }
        link.setCommands(teamCommands(robots, cycle++));
        for (auto& receiver : receivers)
            receiver.feed(bytes);
        if (clock.elapsed() >= seconds * 1000) loop.quit();
    });
    link.connectToPort();
    poll.start(20);
    loop.exec();
    RateResult result;
    result.seconds = clock.isValid() ? clock.elapsed() / 1000.0 : 0.0;
    for (const auto& receiver : receivers)
        result.decoded.push_back(receiver.commandsReceived());
    return result;
}

} // namespace

int runBenchCommand(const QStringList& args) {
    QCommandLineParser p;
    p.setApplicationDescription(
        "Measures parts of the rig. bench radio: the command rate each simulated "
        "robot decodes through the frame codec and the paced link. bench latency: the control "
        "loop on coopdyna-robotsim (rig::HardwareRig), from a camera frame's capture to the first "
        "radio frame written with commands computed from it, idle and with this (the owner's) "
        "thread blocked. bench estop: the real serial worker on a pty pair, from each E-STOP to "
        "its stop frame on the wire.");
    p.addHelpOption();
    p.addPositionalArgument("what", "radio, latency or estop");
    p.addOptions({
        {"robots", "Robots on the radio (1..64, default 1).", "N", "1"},
        {"baud", "Link speed, 8N1 (default 1200).", "B", "1200"},
        {"seconds", "How long to measure (default 10; rig time, wall time with --pty).", "S", "10"},
        {"bit-error-rate", "Simulated link: probability that a bit flips (default 0).", "P", "0"},
        {"pty",
         "Measure the real serial worker writing to a pty pair instead of the simulated link."},
    });
    p.addOptions(latencyBenchOptions());
    if (!p.parse(args)) throw BadInput(p.errorText().toStdString());
    if (p.isSet("help")) {
        printHelp(p, "bench");
        return kExitOk;
    }
    const QStringList what = p.positionalArguments();
    if (what.size() == 1 && what[0] == "latency") return runLatencyBench(p);
    if (what.size() == 1 && what[0] == "estop") return runEmergencyStopBench(p);
    if (what.size() != 1 || what[0] != "radio")
        throw BadInput("say what to measure: bench radio [--robots N] [--baud B] [--seconds S], "
                       "or bench latency [--seconds S] [--block-ms MS], or bench estop "
                       "[--engagements N] [--baud B] [--robots N]");
    const int robots = static_cast<int>(integerOption(p, "robots", 1, radio::kMaxRobots));
    const int baud = static_cast<int>(integerOption(p, "baud", 50, 4000000));
    const double seconds = doubleOption(p, "seconds");
    if (seconds <= 0 || seconds > 86400) throw BadInput("--seconds: must be in (0, 86400]");
    const double ber = doubleOption(p, "bit-error-rate");
    if (ber < 0 || ber > 0.5) throw BadInput("--bit-error-rate: must be in [0, 0.5]");
    if (p.isSet("pty") && ber > 0)
        throw BadInput("--bit-error-rate applies to the simulated link only");

    const RateResult r = p.isSet("pty") ? benchPty(robots, baud, seconds)
                                        : benchSimulated(robots, baud, seconds, ber);
    if (r.seconds <= 0) throw std::runtime_error("the link never came up");
    const long least = *std::min_element(r.decoded.begin(), r.decoded.end());
    long total = 0;
    for (long d : r.decoded)
        total += d;
    const int groups = (robots + radio::kRobotsPerFrame - 1) / radio::kRobotsPerFrame;
    std::size_t round = 0; // bytes of one round of frames (one command per robot)
    for (int g = 0; g < groups; ++g)
        round += static_cast<std::size_t>(radio::frameSize(
            std::min(radio::kRobotsPerFrame, robots - g * radio::kRobotsPerFrame)));
    std::printf("link: %s, %d baud 8N1 (%.0f bytes/s), %d robot%s, %zu bytes per round of frames\n",
                p.isSet("pty") ? "serial worker on a pty" : "simulated", baud, baud / 10.0, robots,
                robots == 1 ? "" : "s", round);
    std::printf("measured %.2f s: commands decoded per robot: min %ld, mean %.1f\n", r.seconds,
                least, static_cast<double>(total) / robots);
    std::printf("airtime limit: %.2f commands/s per robot\n",
                baud / 10.0 / static_cast<double>(round));
    std::printf("control_rate_hz: %.2f\n", least / r.seconds);
    return kExitOk;
}

} // namespace coopdyna::cli
