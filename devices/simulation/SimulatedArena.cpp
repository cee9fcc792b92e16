#include "simulation/SimulatedArena.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace coopdyna::sim {

const char* contactKindName(ContactKind kind) {
    switch (kind) {
    case ContactKind::Wall:
        return "wall";
    case ContactKind::Obstacle:
        return "obstacle";
    case ContactKind::Robot:
        return "robot";
    }
    return "?";
}

SimulatedArena::SimulatedArena(Maze maze, RobotPhysics physics,
                               const std::vector<GroundPose>& starts, std::uint64_t seed)
    : maze_(std::move(maze)) {
    if (auto problem = validate(physics)) throw std::invalid_argument(*problem);
    if (starts.empty() || static_cast<int>(starts.size()) > radio::kMaxRobots)
        throw std::invalid_argument("the simulated arena holds 1..64 robots");
    for (std::size_t r = 0; r < starts.size(); ++r) {
        robots_.emplace_back(physics, starts[r], mixSeed(seed, r));
        receivers_.emplace_back(static_cast<int>(r));
    }
    lastContact_.resize(starts.size());
}

void SimulatedArena::receive(std::span<const std::uint8_t> bytes) {
    for (std::size_t r = 0; r < robots_.size(); ++r)
        if (auto c = receivers_[r].feed(bytes)) robots_[r].receive(*c, time_);
}

// The first thing the body disc at `p` would touch: the arena's walls, an obstacle cell, a robot.
std::optional<ContactEvent> SimulatedArena::contactAt(int r, const GroundPose& p) const {
    const double radius = robots_[static_cast<std::size_t>(r)].physics().bodyRadius;
    const double side = maze_.cellSide();
    if (p.x < radius || p.y < radius || p.x > maze_.cols() * side - radius ||
        p.y > maze_.rows() * side - radius)
        return ContactEvent{time_, r, ContactKind::Wall, -1};
    const Cell lo = cellAtGround(p.x - radius, p.y - radius, side);
    const Cell hi = cellAtGround(p.x + radius, p.y + radius, side);
    for (int row = lo.row; row <= hi.row; ++row)
        for (int col = lo.col; col <= hi.col; ++col) {
            if (!maze_.isObstacle({row, col})) continue;
            // Distance from the disc's centre to the cell's square.
            const double dx = std::max({col * side - p.x, 0.0, p.x - (col + 1) * side});
            const double dy = std::max({row * side - p.y, 0.0, p.y - (row + 1) * side});
            if (dx * dx + dy * dy < radius * radius)
                return ContactEvent{time_, r, ContactKind::Obstacle, -1};
        }
    for (int o = 0; o < robotCount(); ++o) {
        if (o == r) continue;
        const GroundPose& q = robots_[static_cast<std::size_t>(o)].pose();
        const double reach = radius + robots_[static_cast<std::size_t>(o)].physics().bodyRadius;
        if (std::hypot(q.x - p.x, q.y - p.y) < reach)
            return ContactEvent{time_, r, ContactKind::Robot, o};
    }
    return std::nullopt;
}

void SimulatedArena::step(double dt) {
    time_ += dt;
    for (int r = 0; r < robotCount(); ++r) {
        DifferentialDriveRobot& robot = robots_[static_cast<std::size_t>(r)];
        const GroundPose before = robot.pose();
        const GroundPose next = robot.predict(dt, time_);
        std::optional<ContactEvent> contact = contactAt(r, next);
        // Moving away from what it already touches is allowed (a robot must be able to back off).
        if (contact && contactAt(r, before)) {
            const bool away = [&] {
                if (contact->kind != ContactKind::Robot) return false;
                const GroundPose& q = robots_[static_cast<std::size_t>(contact->other)].pose();
                return std::hypot(q.x - next.x, q.y - next.y) >
                       std::hypot(q.x - before.x, q.y - before.y);
            }();
            if (away) contact.reset();
        }
        if (contact) {
            ContactState& last = lastContact_[static_cast<std::size_t>(r)];
            const bool same = last.kind == contact->kind && last.other == contact->other &&
                              time_ - last.last <= kContactMemory;
            if (!same) contacts_.push_back(*contact);
            last = {contact->kind, contact->other, time_};
        }
        robot.commit(!contact);
    }
}

} // namespace coopdyna::sim
