#include "control/PositionHeadingController.h"

#include "simulation/DifferentialDriveRobot.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace coopdyna;

namespace {

struct DriveResult {
    bool arrived = false;
    double time = 0;
    bool leftCorridor = false;
    GroundPose end;
};

// Drives a model robot from the centre of `from` to the centre of `to` (neighbours), closing the
// loop at `controlHz` on exact poses, and watches that it stays inside the two cells.
DriveResult drive(Cell from, Cell to, double heading, double controlHz, std::uint64_t seed,
                  const ControllerParameters& params = {}) {
    const double side = 0.25;
    sim::RobotPhysics physics;
    GroundPose start = cellCentre(from, side);
    start.heading = heading;
    sim::DifferentialDriveRobot robot(physics, start, seed);
    PositionHeadingController controller(params);
    const GroundPose target = cellCentre(to, side);
    const double dt = 0.001;
    const int perControl = static_cast<int>(std::lround(1.0 / controlHz / dt));
    DriveResult result;
    const double minX = std::min(from.col, to.col) * side,
                 maxX = (std::max(from.col, to.col) + 1) * side;
    const double minY = std::min(from.row, to.row) * side,
                 maxY = (std::max(from.row, to.row) + 1) * side;
    for (int i = 0; i < 20000; ++i) {
        const double now = i * dt;
        if (i % perControl == 0) {
            if (controller.arrived(robot.pose(), target)) {
                result.arrived = true;
                result.time = now;
                break;
            }
            robot.receive(controller.update(robot.pose(), target, perControl * dt), now);
        }
        robot.predict(dt, now);
        robot.commit(true);
        const GroundPose& p = robot.pose();
        if (p.x < minX || p.x > maxX || p.y < minY || p.y > maxY) result.leftCorridor = true;
    }
    result.end = robot.pose();
    return result;
}

} // namespace

TEST(PositionHeadingController, ReachesEachNeighbourFromEveryStartHeading) {
    const Cell from{2, 2};
    for (Action a : kAllActions)
        for (int deg = -180; deg < 180; deg += 15) {
            const DriveResult r = drive(from, neighbour(from, a), deg * M_PI / 180.0, 25.0,
                                        static_cast<std::uint64_t>(deg + 1000));
            EXPECT_TRUE(r.arrived) << actionName(a) << " from " << deg << " deg";
            EXPECT_FALSE(r.leftCorridor) << actionName(a) << " from " << deg << " deg";
            EXPECT_LT(r.time, 8.0) << actionName(a) << " from " << deg << " deg";
        }
}

TEST(PositionHeadingController, WorksAtTheSixteenRobotControlRate) {
    // 16 robots share a 1200 bps link: about 6.7 commands/s each.
    for (int deg = -180; deg < 180; deg += 30) {
        const DriveResult r = drive({1, 1}, {1, 2}, deg * M_PI / 180.0, 6.6, 5);
        EXPECT_TRUE(r.arrived) << deg;
        EXPECT_FALSE(r.leftCorridor) << deg;
    }
}

TEST(PositionHeadingController, StopsInsideTheRadiusAndTurnsTowardsTheError) {
    PositionHeadingController c;
    const GroundPose target{1.0, 1.0, 0};
    EXPECT_EQ(c.update({1.01, 1.0, 2.0}, target, 0.04), DriveCommand::stop());
    const DriveCommand left = c.update({0.5, 1.0, -0.3}, target, 0.04); // needs +heading
    EXPECT_GT(left.differential, 0);
    EXPECT_TRUE(left.drive);
    c.reset();
    const DriveCommand back = c.update({0.5, 1.0, M_PI}, target, 0.04);
    EXPECT_FALSE(back.drive); // facing away: turn on the spot
    EXPECT_NEAR(std::abs(back.differential), c.parameters().maxDifferential, 1e-12);
}

TEST(PositionHeadingController, HeadingErrorWrapsAcrossPi) {
    PositionHeadingController c;
    // Target straight behind-left at bearing 179 deg, robot heading -179 deg: error is -2 deg.
    const GroundPose pose{0, 0, -179 * M_PI / 180};
    const GroundPose target{std::cos(179 * M_PI / 180), std::sin(179 * M_PI / 180), 0};
    const DriveCommand cmd = c.update(pose, target, 0.04);
    EXPECT_TRUE(cmd.drive);
    EXPECT_LT(cmd.differential, 0);
    EXPECT_GT(cmd.differential, -0.1);
}

TEST(PositionHeadingController, IntegralDoesNotWindUpWhileSaturated) {
    ControllerParameters p;
    p.ki = 5.0;
    p.integralLimit = 1.0;
    PositionHeadingController c(p);
    const GroundPose target{1, 0, 0};
    // A long time at a large error: saturated, so the integral must stay put.
    for (int i = 0; i < 500; ++i)
        c.update({0, 0, -1.5}, target, 0.04);
    // Then the error changes sign: a wound-up integral would keep the output at +max.
    const DriveCommand cmd = c.update({0, 0, 0.2}, target, 0.04);
    EXPECT_LT(cmd.differential, 0);
}

TEST(ControllerParameters, ValidateNamesTheProblem) {
    ControllerParameters p;
    EXPECT_FALSE(validate(p));
    p.arrivalRadius = 0;
    EXPECT_EQ(validate(p).value_or(""), "arrival radius must be positive");
    p = {};
    p.maxDifferential = 2;
    EXPECT_TRUE(validate(p));
}
