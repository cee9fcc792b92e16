// Draws the arena (maze, robots, learned tables) through any ground->device mapping: a top-down
// projection or a camera homography (paper, eq. 2), so one painter serves both views.
#pragma once

#include "GroundToDevice.h"
#include "TeamSnapshot.h"

#include <QFlags>
#include <QTransform>
#include <vector>

class QPainter;

namespace coopdyna {

enum class ArenaLayer : unsigned {
    Grid = 1u << 0,
    Obstacles = 1u << 1, // the true maze
    Knowledge = 1u << 2, // the focus robot's world model: unknown cells shaded, known obstacles
    GoalAndHomes = 1u << 3,
    Robots = 1u << 4,
    Targets = 1u << 5,
    PolicyArrows = 1u << 6,
    EvaluationHeatMap = 1u << 7,
};
Q_DECLARE_FLAGS(ArenaLayers, ArenaLayer)
Q_DECLARE_OPERATORS_FOR_FLAGS(ArenaLayers)

inline constexpr ArenaLayers kAllArenaLayers =
    ArenaLayers(0xffu & ~static_cast<unsigned>(ArenaLayer::Knowledge));

// What to draw: the maze always; the team when a run has published a snapshot.
struct ArenaScene {
    const Maze* maze = nullptr;
    const TeamSnapshot* team = nullptr; // may be null
    std::vector<Cell> plannedHomes;     // where robots start, drawn when there is no team yet
    // Robots whose arrows are drawn (1-based ids); empty: none. The heat map and the knowledge
    // layer use the first of them.
    std::vector<int> focusRobots;
    Leg heatMapLeg = Leg::Forward;
    ArenaLayers layers = kAllArenaLayers;
    bool overCamera = false; // lighter fills so that the camera image stays visible
    // Readable at every size (issue 27): a robot's disc is at least this radius on the device
    // however small its cell is drawn, and the goal and the homes are marked at least this size.
    double minRobotRadiusPx = 3;
    double minMarkerPx = 0;
};

class ArenaPainter {
public:
    // `groundToDevice` maps ground metres to device pixels; it may be projective, or curved by a
    // camera's lens (then lines are drawn as sampled polylines and cells as mapped quads).
    static void paint(QPainter& painter, const GroundToDevice& groundToDevice,
                      const ArenaScene& scene);

    // A top-down mapping that fits the maze into `rect` with a margin, keeping cells square.
    static QTransform fitTopDown(const Maze& maze, const QRectF& rect, double marginPx = 12);
};

} // namespace coopdyna
