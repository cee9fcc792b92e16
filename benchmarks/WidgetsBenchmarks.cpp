// Speed of the arena view's painting (docs/performance-gui.md): 16 robots on a 64x64 maze, all
// layers, 1280x720, into a QImage, offscreen.
#include "ArenaPainter.h"
#include "RobotColours.h"
#include "random/Random.h"

#include <QGuiApplication>
#include <QImage>
#include <QPainter>
#include <benchmark/benchmark.h>
#include <cstdlib>

using namespace coopdyna;

namespace {

// A deterministic 64x64 maze with ~25 % obstacles and a team whose tables are full: every free cell
// has an arrow and a value, as late in a long run.
std::shared_ptr<TeamSnapshot> bigTeam(int side, int robots) {
    auto team = std::make_shared<TeamSnapshot>();
    Maze maze(side, side, 0.25);
    Random rng(42);
    for (int r = 0; r < side; ++r)
        for (int c = 0; c < side; ++c)
            if (rng.chance(0.25)) maze.setObstacle({r, c}, true);
    maze.setObstacle({side - 1, side - 1}, false);
    maze.setGoal({side - 1, side - 1});
    team->maze = maze;
    const int cells = maze.shape().cellCount();
    for (int k = 1; k <= robots; ++k) {
        RobotSnapshot r;
        r.id = k;
        r.position = {k * 3 % side, k * 7 % side};
        r.home = {0, k - 1};
        r.target = maze.goal();
        r.heading = k * 0.4;
        r.arrows.resize(static_cast<std::size_t>(cells));
        r.knowledge.resize(static_cast<std::size_t>(cells));
        r.evaluation[0].resize(static_cast<std::size_t>(cells));
        r.evaluation[1].resize(static_cast<std::size_t>(cells));
        for (int i = 0; i < cells; ++i) {
            r.arrows[static_cast<std::size_t>(i)] = static_cast<std::int8_t>(rng.below(4));
            r.knowledge[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(rng.below(3));
            r.evaluation[0][static_cast<std::size_t>(i)] = static_cast<float>(rng.uniform());
            r.evaluation[1][static_cast<std::size_t>(i)] = static_cast<float>(rng.uniform() - 0.2);
        }
        team->robots.push_back(std::move(r));
    }
    return team;
}

// Paints the 64x64 maze with 16 robots and every layer into a 1280x720 image, once per iteration.
void paintScene(benchmark::State& state, const ArenaScene& scene, const QTransform& t,
                QColor background) {
    QImage image(1280, 720, QImage::Format_ARGB32_Premultiplied);
    for (auto _ : state) {
        image.fill(background);
        QPainter p(&image);
        ArenaPainter::paint(p, t, scene);
        p.end();
        benchmark::DoNotOptimize(image.constBits());
    }
}

ArenaScene sceneOf(const TeamSnapshot& team) {
    ArenaScene scene;
    scene.maze = &team.maze;
    scene.team = &team;
    scene.layers = kAllArenaLayers;
    scene.focusRobots = {1};
    return scene;
}

void paintTopDown(benchmark::State& state, bool allRobotsArrows) {
    const auto team = bigTeam(64, 16);
    ArenaScene scene = sceneOf(*team);
    if (allRobotsArrows)
        for (int r = 2; r <= 16; ++r)
            scene.focusRobots.push_back(r);
    paintScene(state, scene, ArenaPainter::fitTopDown(team->maze, QRectF(0, 0, 1280, 720)),
               QColor(228, 231, 236));
    state.SetLabel(allRobotsArrows ? "16 robots, arrows of all 16" : "16 robots, arrows of one");
}

void BM_ArenaPaint64x64_16Robots_1280x720(benchmark::State& state) {
    paintTopDown(state, false);
}
void BM_ArenaPaint64x64_16Robots_AllArrows_1280x720(benchmark::State& state) {
    paintTopDown(state, true);
}

// The same scene through a projective ground->image map (the camera overlay).
void BM_ArenaPaintProjective64x64_16Robots_1280x720(benchmark::State& state) {
    const auto team = bigTeam(64, 16);
    ArenaScene scene = sceneOf(*team);
    scene.overCamera = true;
    // Ground (16 m x 16 m) -> image: a mild perspective.
    paintScene(state, scene, QTransform(40, 0, 0.0004, -4, 38, 0.002, 300, 60, 1),
               QColor(90, 110, 90));
}

} // namespace

BENCHMARK(BM_ArenaPaint64x64_16Robots_1280x720)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArenaPaint64x64_16Robots_AllArrows_1280x720)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArenaPaintProjective64x64_16Robots_1280x720)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
    // Fonts and the raster engine need a QGuiApplication; no display is needed.
    setenv("QT_QPA_PLATFORM", "offscreen", 0);
    QGuiApplication app(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
