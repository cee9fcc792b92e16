#include "ArenaPainter.h"

#include "RobotColours.h"
#include "learning/WorldModel.h"

#include <QImage>
#include <QLineF>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>

namespace coopdyna {

namespace {

QPointF centre(Cell c, double side) {
    return {(c.col + 0.5) * side, (c.row + 0.5) * side};
}

QRectF cellRect(Cell c, double side) {
    return {c.col * side, c.row * side, side, side};
}

const RobotSnapshot* robotById(const TeamSnapshot* team, int id) {
    if (!team) return nullptr;
    for (const RobotSnapshot& r : team->robots)
        if (r.id == id) return &r;
    return nullptr;
}

// Device pixels per metre around ground point p (the mapping may be projective).
double pixelsPerMetre(const GroundToDevice& t, QPointF p, double side) {
    const QPointF a = t.map(p);
    const QPointF b = t.map(p + QPointF(side, 0));
    const QPointF c = t.map(p + QPointF(0, side));
    return std::sqrt(std::max(QLineF(a, b).length() * QLineF(a, c).length(), 1e-9)) / side;
}

// The cell layers (heat map, knowledge, obstacles) composed into one image of one pixel per cell,
// so that a projective mapping textures a single image instead of three.
QImage cellLayersImage(const Maze& maze, const RobotSnapshot* focus, const ArenaScene& scene) {
    const ArenaLayers layers = scene.layers;
    const int cells = maze.shape().cellCount();
    QImage image(maze.cols(), maze.rows(), QImage::Format_ARGB32_Premultiplied);
    image.fill(scene.overCamera ? QColor(Qt::transparent) : QColor(252, 252, 250));
    auto* px = reinterpret_cast<QRgb*>(image.bits());
    const int stride = image.bytesPerLine() / 4;
    auto at = [&](int i) -> QRgb& {
        const Cell c = maze.shape().cellAt(i);
        return px[c.row * stride + c.col];
    };
    auto over = [](QRgb top, QRgb bottom) { // premultiplied source-over
        const int a = qAlpha(top);
        auto mix = [&](int t, int b) { return t + b * (255 - a) / 255; };
        return qRgba(mix(qRed(top), qRed(bottom)), mix(qGreen(top), qGreen(bottom)),
                     mix(qBlue(top), qBlue(bottom)), mix(a, qAlpha(bottom)));
    };
    // Evaluation values as colours: warm for positive, cool for negative, scaled by the largest
    // |V|.
    if (layers & ArenaLayer::EvaluationHeatMap && focus) {
        const std::vector<float>& values = focus->evaluation[static_cast<int>(scene.heatMapLeg)];
        if (static_cast<int>(values.size()) == cells) {
            float top = 1e-6f;
            for (float v : values)
                top = std::max(top, std::abs(v));
            const int alpha = scene.overCamera ? 150 : 200;
            for (int i = 0; i < cells; ++i) {
                const float v = values[static_cast<std::size_t>(i)] / top;
                if (v == 0) continue;
                const double t = std::sqrt(std::min(1.0f, std::abs(v)));
                QColor c = v > 0 ? QColor::fromHsvF(0.13 - 0.11 * t, 0.10 + 0.62 * t, 1.0)
                                 : QColor::fromHsvF(0.58, 0.15 + 0.6 * t, 1.0);
                c.setAlpha(alpha);
                at(i) = over(qPremultiply(c.rgba()), at(i));
            }
        }
    }
    const QRgb black = qPremultiply(qRgba(28, 30, 36, scene.overCamera ? 170 : 255));
    if (layers & ArenaLayer::Knowledge && focus &&
        static_cast<int>(focus->knowledge.size()) == cells) {
        const QRgb unknown = qPremultiply(qRgba(196, 200, 208, 255));
        for (int i = 0; i < cells; ++i) {
            const auto k =
                static_cast<CellKnowledge>(focus->knowledge[static_cast<std::size_t>(i)]);
            if (k == CellKnowledge::Unknown) at(i) = unknown;
            if (k == CellKnowledge::Obstacle) at(i) = black;
        }
    }
    if (layers & ArenaLayer::Obstacles)
        for (int i = 0; i < cells; ++i)
            if (maze.isObstacle(maze.shape().cellAt(i))) at(i) = black;
    return image;
}

// One pixel per cell, stretched over the arena (textured through the mapping, projective or not).
// Through a lens, each cell is a quad between its mapped corners instead.
void drawCellImage(QPainter& p, const GroundToDevice& device, const Maze& maze,
                   const QImage& image) {
    const double s = maze.cellSide();
    if (!device.curved()) {
        p.drawImage(QRectF(0, 0, maze.cols() * s, maze.rows() * s), image);
        return;
    }
    QVector<QPointF> corners;
    corners.reserve((maze.rows() + 1) * (maze.cols() + 1));
    for (int r = 0; r <= maze.rows(); ++r)
        for (int c = 0; c <= maze.cols(); ++c)
            corners.append(QPointF(c * s, r * s));
    corners = device.map(corners);
    const auto at = [&](int r, int c) { return corners[r * (maze.cols() + 1) + c]; };
    p.save();
    p.resetTransform();
    p.setPen(Qt::NoPen);
    for (int r = 0; r < maze.rows(); ++r)
        for (int c = 0; c < maze.cols(); ++c) {
            const QColor colour = image.pixelColor(c, r);
            if (colour.alpha() == 0) continue;
            p.setBrush(colour);
            p.drawPolygon(QPolygonF{at(r, c), at(r, c + 1), at(r + 1, c + 1), at(r + 1, c)});
        }
    p.restore();
}

void useCell(QPainter& p, const GroundToDevice& device, const QRectF& cell);

// A frame inside each of `cells` (a change of the world, issue 29).
void drawCellOutlines(QPainter& p, const GroundToDevice& device, double side,
                      const std::vector<Cell>& cells, const QColor& colour, Qt::PenStyle style) {
    if (cells.empty()) return;
    QPen pen(colour);
    pen.setCosmetic(true);
    pen.setWidthF(2.5);
    pen.setStyle(style);
    p.setPen(pen);
    p.setBrush(Qt::NoBrush);
    for (Cell c : cells) {
        const QRectF r = cellRect(c, side);
        useCell(p, device, r);
        p.drawRect(r.adjusted(side * 0.12, side * 0.12, -side * 0.12, -side * 0.12));
    }
}

// Through a lens, fills and ellipses inside one cell are drawn through the projective map that
// puts that cell's corners where the lens does.
void useCell(QPainter& p, const GroundToDevice& device, const QRectF& cell) {
    if (device.curved()) p.setTransform(device.localTransform(cell));
}

// Straight lines stay straight under a homography: map the end points and draw in device space,
// which spares the painter its projective path handling for thousands of short lines. Through a
// lens they bend: each is drawn as a polyline sampled through the map.
void drawGroundLines(QPainter& p, const GroundToDevice& device, QVector<QLineF>& lines) {
    if (device.curved()) {
        p.save();
        p.resetTransform();
        for (const QLineF& l : lines)
            p.drawPolyline(device.polyline(l));
        p.restore();
        return;
    }
    const QTransform t = p.transform();
    if (t.type() != QTransform::TxProject) {
        p.drawLines(lines);
        return;
    }
    for (QLineF& l : lines)
        l = QLineF(t.map(l.p1()), t.map(l.p2()));
    p.save();
    p.resetTransform();
    p.drawLines(lines);
    p.restore();
}

// A label centred on a ground point, drawn in device space so that it stays upright and legible.
void drawLabel(QPainter& p, const GroundToDevice& t, QPointF ground, double cellPx,
               const QString& text, const QColor& colour, bool bold) {
    if (cellPx < 11) return;
    QFont font = p.font();
    font.setPixelSize(std::clamp(static_cast<int>(cellPx * 0.42), 7, 28));
    font.setBold(bold);
    p.setFont(font);
    p.setPen(colour);
    const QPointF at = t.map(ground);
    p.drawText(QRectF(at.x() - cellPx, at.y() - cellPx, 2 * cellPx, 2 * cellPx), Qt::AlignCenter,
               text);
}

void appendArrow(QVector<QLineF>& lines, QPointF c, Action a, double side, QPointF offset) {
    QPointF d;
    switch (a) {
    case Action::Left:
        d = {-1, 0};
        break;
    case Action::Right:
        d = {1, 0};
        break;
    case Action::Up:
        d = {0, -1};
        break;
    case Action::Down:
        d = {0, 1};
        break;
    }
    const QPointF n(-d.y(), d.x());
    const QPointF from = c + offset - d * (0.28 * side);
    const QPointF tip = c + offset + d * (0.30 * side);
    lines.append(QLineF(from, tip));
    lines.append(QLineF(tip, tip - d * (0.14 * side) + n * (0.11 * side)));
    lines.append(QLineF(tip, tip - d * (0.14 * side) - n * (0.11 * side)));
}

QString homeLabel(int robot) {
    return robot == 1 ? QStringLiteral("S") : QString::number(robot);
}

} // namespace

QTransform ArenaPainter::fitTopDown(const Maze& maze, const QRectF& rect, double marginPx) {
    const double w = std::max(1e-9, maze.cols() * maze.cellSide());
    const double h = std::max(1e-9, maze.rows() * maze.cellSide());
    const double scale = std::max(
        1e-6, std::min((rect.width() - 2 * marginPx) / w, (rect.height() - 2 * marginPx) / h));
    QTransform t;
    t.translate(rect.center().x() - scale * w / 2, rect.center().y() - scale * h / 2);
    t.scale(scale, scale);
    return t;
}

void ArenaPainter::paint(QPainter& p, const GroundToDevice& t, const ArenaScene& scene) {
    if (!scene.maze || scene.maze->rows() <= 0 || scene.maze->cols() <= 0) return;
    const Maze& maze = *scene.maze;
    const double s = maze.cellSide();
    const ArenaLayers layers = scene.layers;
    const QRectF arena(0, 0, maze.cols() * s, maze.rows() * s);
    const double cellPx = pixelsPerMetre(t, arena.center(), s) * s;
    const RobotSnapshot* focus =
        scene.focusRobots.empty() ? nullptr : robotById(scene.team, scene.focusRobots.front());

    p.save();
    p.setRenderHint(QPainter::Antialiasing, false);
    p.setRenderHint(QPainter::SmoothPixmapTransform, false);
    const GroundToDevice device = t.then(p.transform()); // ground -> device, with the painter's own
    p.setTransform(t.projective(), true);

    drawCellImage(p, device, maze, cellLayersImage(maze, focus, scene));

    if (layers & ArenaLayer::Grid && cellPx >= 4) {
        QVector<QLineF> lines;
        lines.reserve(maze.rows() + maze.cols() + 2);
        for (int r = 0; r <= maze.rows(); ++r)
            lines.append(QLineF(0, r * s, arena.width(), r * s));
        for (int c = 0; c <= maze.cols(); ++c)
            lines.append(QLineF(c * s, 0, c * s, arena.height()));
        QPen pen(scene.overCamera ? QColor(255, 255, 255, 150) : QColor(160, 166, 176));
        pen.setCosmetic(true);
        pen.setWidthF(cellPx >= 24 ? 1.0 : 0.6);
        p.setPen(pen);
        drawGroundLines(p, device, lines);
        QPen frame(scene.overCamera ? QColor(255, 255, 255, 220) : QColor(60, 64, 72));
        frame.setCosmetic(true);
        frame.setWidthF(2.0);
        p.setPen(frame);
        p.setBrush(Qt::NoBrush);
        if (device.curved()) {
            QVector<QLineF> border{QLineF(arena.topLeft(), arena.topRight()),
                                   QLineF(arena.topRight(), arena.bottomRight()),
                                   QLineF(arena.bottomRight(), arena.bottomLeft()),
                                   QLineF(arena.bottomLeft(), arena.topLeft())};
            drawGroundLines(p, device, border);
        } else {
            p.drawRect(arena);
        }
    }

    // Cells that differ from the world the run has (issue 29). In a world model: what the robot
    // believes that is no longer so (green: it believes blocked a cell that is free; red: it
    // believes free a cell that is blocked). On the arena: the operator's edit that has not taken
    // effect yet (amber, dashed).
    if (layers & ArenaLayer::Knowledge && focus && scene.team) {
        const StaleKnowledge stale = staleKnowledge(*focus, scene.team->maze);
        drawCellOutlines(p, device, s, stale.believedBlocked, QColor(20, 170, 80), Qt::SolidLine);
        drawCellOutlines(p, device, s, stale.believedFree, QColor(210, 40, 40), Qt::SolidLine);
    } else if (scene.team && scene.team->maze.shape() == maze.shape() &&
               !(scene.team->maze == maze)) {
        std::vector<Cell> pending;
        for (int i = 0; i < maze.shape().cellCount(); ++i) {
            const Cell c = maze.shape().cellAt(i);
            if (maze.isObstacle(c) != scene.team->maze.isObstacle(c)) pending.push_back(c);
        }
        if (maze.goal() != scene.team->maze.goal()) pending.push_back(maze.goal());
        drawCellOutlines(p, device, s, pending, QColor(230, 150, 20), Qt::DashLine);
    }

    // A placement hold (issue 27): each robot's cell as its agent believes it, where the operator
    // must put it, ringed in the robot's colour (the banner names them as (row, column)).
    if (scene.team && scene.team->holds(RunCause::Placement) && !(layers & ArenaLayer::Knowledge))
        for (const RobotSnapshot& r : scene.team->robots) {
            if (!maze.contains(r.position)) continue;
            drawCellOutlines(p, device, s, {r.position}, robotColour(r.id), Qt::DashDotLine);
        }

    // The goal: the true one on the arena, the known one (if any) in a world model.
    std::optional<Cell> goal;
    if (layers & ArenaLayer::GoalAndHomes) {
        if (layers & ArenaLayer::Knowledge)
            goal = focus ? focus->knownGoal : std::nullopt;
        else
            goal = maze.goal();
    }
    if (goal && maze.contains(*goal)) {
        useCell(p, device, cellRect(*goal, s));
        p.fillRect(cellRect(*goal, s), QColor(34, 160, 90, scene.overCamera ? 150 : 220));
    }

    // Homes: of the running team, else where the robots will start.
    std::vector<std::pair<int, Cell>> homes;
    if (scene.team && !scene.team->robots.empty()) {
        for (const RobotSnapshot& r : scene.team->robots)
            if (!(layers & ArenaLayer::Knowledge) || (focus && r.id == focus->id))
                homes.push_back({r.id, r.home});
    } else {
        for (std::size_t i = 0; i < scene.plannedHomes.size(); ++i)
            homes.push_back({static_cast<int>(i) + 1, scene.plannedHomes[i]});
    }
    if (layers & ArenaLayer::GoalAndHomes) {
        for (const auto& [id, home] : homes) {
            if (!maze.contains(home)) continue;
            useCell(p, device, cellRect(home, s));
            QColor fill = robotColour(id);
            fill.setAlpha(40);
            p.fillRect(cellRect(home, s), fill);
            QPen pen(robotColour(id));
            pen.setCosmetic(true);
            pen.setWidthF(2.0);
            pen.setStyle(Qt::DashLine);
            p.setPen(pen);
            p.setBrush(Qt::NoBrush);
            const double inset = 0.08 * s;
            p.drawRect(cellRect(home, s).adjusted(inset, inset, -inset, -inset));
        }
    }

    if (layers & ArenaLayer::PolicyArrows && scene.team) {
        const int n = static_cast<int>(scene.focusRobots.size());
        for (int k = 0; k < n; ++k) {
            const RobotSnapshot* r =
                robotById(scene.team, scene.focusRobots[static_cast<std::size_t>(k)]);
            if (!r || static_cast<int>(r->arrows.size()) != maze.shape().cellCount()) continue;
            // Several robots' arrows side by side: a small offset each, so that they do not hide
            // each other.
            const double spread = n > 1 ? 0.22 * s : 0.0;
            const QPointF offset =
                n > 1 ? QPointF(0, -spread / 2 + spread * k / std::max(1, n - 1)) : QPointF(0, 0);
            QVector<QLineF> lines;
            lines.reserve(3 * static_cast<int>(r->arrows.size()));
            for (int i = 0; i < maze.shape().cellCount(); ++i) {
                const std::int8_t a = r->arrows[static_cast<std::size_t>(i)];
                if (a == kNoArrow) continue;
                // No robot can stand in an obstacle cell: an arrow there would only hide the black.
                const bool blocked = layers & ArenaLayer::Knowledge
                                         ? r->knowledge.size() == r->arrows.size() &&
                                               static_cast<CellKnowledge>(
                                                   r->knowledge[static_cast<std::size_t>(i)]) ==
                                                   CellKnowledge::Obstacle
                                         : (layers & ArenaLayer::Obstacles) &&
                                               maze.isObstacle(maze.shape().cellAt(i));
                if (blocked) continue;
                appendArrow(lines, centre(maze.shape().cellAt(i), s), static_cast<Action>(a), s,
                            offset);
            }
            // A contrasting outline under each arrow, so that it reads on a bright floor and on a
            // dark one alike: white arrows with a dark edge over the camera, dark ones with a light
            // edge on the top-down view.
            QPen pen(n > 1 ? robotColour(r->id).darker(120) : QColor(30, 34, 44));
            if (scene.overCamera) pen.setColor(QColor(255, 255, 255));
            pen.setCosmetic(true);
            const double width = cellPx >= 20 ? 1.6 : 1.0;
            QPen outline(scene.overCamera ? QColor(0, 0, 0, 220) : QColor(255, 255, 255, 230));
            outline.setCosmetic(true);
            outline.setWidthF(width + 2.4);
            outline.setCapStyle(Qt::RoundCap);
            outline.setJoinStyle(Qt::RoundJoin);
            p.setPen(outline);
            QVector<QLineF> under = lines; // drawGroundLines maps its lines in place
            drawGroundLines(p, device, under);
            pen.setWidthF(width);
            p.setPen(pen);
            drawGroundLines(p, device, lines);
        }
    }

    if (layers & ArenaLayer::Targets && scene.team) {
        for (const RobotSnapshot& r : scene.team->robots) {
            if (!r.target || r.finished || !maze.contains(*r.target)) continue;
            if (layers & ArenaLayer::Knowledge && focus && r.id != focus->id) continue;
            QPen pen(robotColour(r.id));
            pen.setCosmetic(true);
            pen.setWidthF(2.5);
            p.setPen(pen);
            p.setBrush(Qt::NoBrush);
            const QPointF c = centre(*r.target, s);
            useCell(p, device, cellRect(*r.target, s));
            const double radius = (0.22 + 0.05 * ((r.id - 1) % 3)) * s;
            p.drawEllipse(c, radius, radius);
        }
    }

    p.restore();

    // Labels and robots in device space: upright, round and of a legible size whatever the mapping.
    p.save();
    p.setRenderHint(QPainter::Antialiasing, true);
    // Cells drawn smaller than the minimum marker (a large maze in a small view): the goal and the
    // homes get a marker of that size centred on their cell, so that they are not lost as a pixel.
    const double marker = scene.minMarkerPx;
    const bool markers = cellPx < marker;
    if (markers && layers & ArenaLayer::GoalAndHomes) {
        for (const auto& [id, home] : homes) {
            if (!maze.contains(home)) continue;
            QPen pen(robotColour(id), 2.0, Qt::DashLine);
            p.setPen(pen);
            p.setBrush(Qt::NoBrush);
            const QPointF at = device.map(centre(home, s));
            p.drawRect(QRectF(at.x() - marker / 2, at.y() - marker / 2, marker, marker));
        }
    }
    if (markers && goal && maze.contains(*goal)) {
        const QPointF at = device.map(centre(*goal, s));
        p.setPen(QPen(Qt::white, 1.5));
        p.setBrush(QColor(34, 160, 90));
        p.drawRect(QRectF(at.x() - marker / 2, at.y() - marker / 2, marker, marker));
    }
    if (goal && maze.contains(*goal))
        drawLabel(p, device, centre(*goal, s), std::max(cellPx, markers ? marker : 0.0),
                  QStringLiteral("G"), Qt::white, true);
    if (layers & ArenaLayer::GoalAndHomes && !markers) {
        for (const auto& [id, home] : homes)
            if (maze.contains(home))
                drawLabel(p, device, centre(home, s) + QPointF(0.3 * s, 0.3 * s), cellPx * 0.55,
                          homeLabel(id), robotColour(id).darker(130), true);
    }
    if (layers & ArenaLayer::Robots && scene.team) {
        for (const RobotSnapshot& r : scene.team->robots) {
            if (!maze.contains(r.position)) continue;
            if (layers & ArenaLayer::Knowledge && focus && r.id != focus->id) continue;
            // On the rig, the tracked pose (continuous, on the floor); on the grid, the cell's
            // centre.
            const QPointF g =
                r.groundPose ? QPointF(r.groundPose->x, r.groundPose->y) : centre(r.position, s);
            const double heading = r.groundPose ? r.groundPose->heading : r.heading;
            const QPointF at = device.map(g);
            const double radius =
                std::max(scene.minRobotRadiusPx, 0.34 * pixelsPerMetre(device, g, s) * s);
            const QColor colour = robotColour(r.id);
            p.setPen(QPen(Qt::white, std::max(1.0, radius * 0.12)));
            p.setBrush(r.finished ? colour.lighter(150) : colour);
            p.drawEllipse(at, radius, radius);
            if (r.tracked && !*r.tracked) {
                // The tracker lost this robot: its last pose, crossed out.
                p.setPen(QPen(QColor(255, 60, 60), std::max(2.0, radius * 0.2)));
                p.drawLine(at + QPointF(-radius, -radius), at + QPointF(radius, radius));
                p.drawLine(at + QPointF(-radius, radius), at + QPointF(radius, -radius));
            }
            // Heading: a wedge towards the direction of the last move, measured on the ground.
            const QPointF ahead =
                device.map(g + QPointF(std::cos(heading), std::sin(heading)) * (0.3 * s));
            QLineF dir(at, ahead);
            if (dir.length() > 1e-6) {
                dir.setLength(radius);
                const QPointF tip = dir.p2();
                QLineF side = dir;
                side.setAngle(dir.angle() + 90);
                side.setLength(radius * 0.45);
                QLineF other = dir;
                other.setAngle(dir.angle() - 90);
                other.setLength(radius * 0.45);
                const QPointF base = at + (tip - at) * 0.35;
                QPolygonF wedge{tip, base + (side.p2() - at), base + (other.p2() - at)};
                p.setPen(Qt::NoPen);
                p.setBrush(QColor(255, 220, 40));
                p.drawPolygon(wedge);
            }
            if (radius >= 7) {
                QFont font = p.font();
                font.setPixelSize(std::clamp(static_cast<int>(radius * 0.9), 7, 24));
                font.setBold(true);
                p.setFont(font);
                p.setPen(Qt::white);
                p.drawText(QRectF(at.x() - radius, at.y() - radius, 2 * radius, 2 * radius),
                           Qt::AlignCenter, QString::number(r.id));
            }
        }
    }
    p.restore();
}

} // namespace coopdyna
