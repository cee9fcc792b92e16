#include "rig/SimulatedRig.h"

#include "rig/RigTrialSupervisor.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace coopdyna::rig {

std::optional<std::string> validate(const SimulatedRigSettings& s) {
    if (auto p = sim::validate(s.physics)) return p;
    if (s.baud <= 0) return "baud must be positive";
    if (!std::isfinite(s.bitErrorRate) || s.bitErrorRate < 0 || s.bitErrorRate > 0.5)
        return "bit error rate must be in [0, 0.5]";
    if (!std::isfinite(s.physicsStep) || s.physicsStep <= 0 || s.physicsStep > 0.02)
        return "physics step must be in (0, 0.02] s";
    if (!std::isfinite(s.trackingRate) || s.trackingRate <= 0 ||
        s.trackingRate > 1.0 / s.physicsStep)
        return "tracking rate must be positive and at most one update per physics step";
    if (!std::isfinite(s.poseNoise) || s.poseNoise < 0 || !std::isfinite(s.headingNoise) ||
        s.headingNoise < 0)
        return "pose noise must be non-negative";
    return std::nullopt;
}

GroundTruthPoseSource::GroundTruthPoseSource(const sim::SimulatedArena& arena, double positionNoise,
                                             double headingNoise, std::uint64_t seed)
    : arena_(arena), positionNoise_(positionNoise), headingNoise_(headingNoise), rng_(seed),
      hidden_(static_cast<std::size_t>(arena.robotCount()), false) {}

std::vector<std::optional<GroundPose>> GroundTruthPoseSource::poses(double) {
    std::vector<std::optional<GroundPose>> out;
    for (int r = 0; r < arena_.robotCount(); ++r) {
        if (hidden_[static_cast<std::size_t>(r)]) {
            out.emplace_back();
            continue;
        }
        GroundPose p = arena_.robot(r).pose();
        p.x += positionNoise_ * rng_.normal();
        p.y += positionNoise_ * rng_.normal();
        p.heading = wrapAngle(p.heading + headingNoise_ * rng_.normal());
        out.emplace_back(p);
    }
    return out;
}

void GroundTruthPoseSource::setHidden(int robot, bool hidden) {
    hidden_.at(static_cast<std::size_t>(robot)) = hidden;
}

namespace {

std::vector<GroundPose> startPoses(const Maze& maze, const std::vector<Cell>& homes,
                                   std::uint64_t seed) {
    Random rng(mixSeed(seed, 7));
    std::vector<GroundPose> starts;
    for (Cell c : homes) {
        GroundPose p = cellCentre(c, maze.cellSide());
        p.heading = wrapAngle(2 * M_PI * rng.uniform());
        starts.push_back(p);
    }
    return starts;
}

} // namespace

SimulatedRig::SimulatedRig(const Maze& maze, const std::vector<Cell>& homes,
                           SimulatedRigSettings settings)
    : settings_(settings),
      arena_(std::make_unique<sim::SimulatedArena>(maze, settings.physics,
                                                   startPoses(maze, homes, settings.seed),
                                                   mixSeed(settings.seed, 3))),
      scheduler_(static_cast<int>(homes.size()), settings.baud),
      link_(settings.baud, settings.bitErrorRate, mixSeed(settings.seed, 5)) {
    if (auto problem = validate(settings_)) throw std::invalid_argument(*problem);
    auto truth = std::make_unique<GroundTruthPoseSource>(
        *arena_, settings_.poseNoise, settings_.headingNoise, mixSeed(settings_.seed, 9));
    groundTruth_ = truth.get();
    poseSource_ = std::move(truth);
}

void SimulatedRig::step() {
    const double now = arena_->time();
    if (!linkCut_) {
        const auto frame = scheduler_.takeFrame(now);
        if (!frame.empty()) link_.write(frame);
    }
    const auto bytes = link_.deliver(now);
    if (!linkCut_) arena_->receive(bytes);
    arena_->step(settings_.physicsStep);
}

bool SimulatedRigLoop::runUntil(double until,
                                const std::function<void(const SimulatedRig&)>& afterStep) {
    const double period = 1.0 / rig_.settings().trackingRate;
    while (!supervisor_.finished() && rig_.time() < until) {
        if (rig_.time() + 1e-9 >= nextControl_) {
            nextControl_ += period;
            ++cycles_;
            commands_ = supervisor_.update(rig_.time(), rig_.poseSource().poses(rig_.time()),
                                           rig_.linkUp());
            rig_.setCommands(commands_);
        }
        rig_.step();
        if (afterStep) afterStep(rig_);
    }
    if (supervisor_.finished()) rig_.stopAll();
    return supervisor_.finished();
}

void SimulatedRigLoop::setTimeScale(double timeScale) {
    const double period = timeScale > 0 ? 1.0 / rig_.settings().trackingRate / timeScale : 0.0;
    supervisor_.setControlPeriod(std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(period)));
}

bool runOnSimulatedRig(SimulatedRig& rig, RigTrialSupervisor& supervisor, double timeScale,
                       double maxSeconds,
                       const std::function<void(const SimulatedRig&)>& afterStep) {
    SimulatedRigLoop loop(rig, supervisor);
    loop.setTimeScale(timeScale);
    const double period = 1.0 / rig.settings().trackingRate;
    const auto wallStart = std::chrono::steady_clock::now();
    const double rigStart = rig.time();
    while (!loop.runUntil(std::min(maxSeconds, rig.time() + period), afterStep) &&
           rig.time() < maxSeconds) {
        if (timeScale > 0) {
            const auto due =
                wallStart + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>((rig.time() - rigStart) / timeScale));
            std::this_thread::sleep_until(due);
        }
    }
    rig.stopAll();
    return supervisor.finished();
}

} // namespace coopdyna::rig
