// The arena view: the maze and the team top-down, or over a camera image through the ground->image
// camera's ground map (homography and lens); zoom, pan, follow a robot, toggleable layers and maze
// painting with the mouse.
#pragma once

#include "ArenaPainter.h"
#include "geometry/PlaneHomography.h"
#include "vision/CameraGroundMap.h"

#include <QImage>
#include <QWidget>
#include <optional>

class QMenu;
class QToolBar;
class QToolButton;

namespace coopdyna {

enum class MazeTool { None, Obstacle, Erase, Goal, Home };

// What click-to-calibrate draws over the camera image: the points so far (image pixels), their
// reprojection residuals, the prompt for the next click and the candidate fit (image -> ground).
struct CalibrationOverlay {
    std::vector<QPointF> points;
    std::vector<double> residualsPx; // empty until a fit exists
    QString prompt;
    std::optional<QPointF> nextHint; // where the next corner should be (image px), if known
    std::optional<PlaneHomography> candidate;
};

class ArenaView : public QWidget {
    Q_OBJECT
public:
    explicit ArenaView(QWidget* parent = nullptr);

    void setMaze(const Maze& maze);
    const Maze& maze() const { return maze_; }
    void setTeam(TeamSnapshotPtr team);
    const TeamSnapshotPtr& team() const { return team_; }
    void setPlannedHomes(std::vector<Cell> homes);
    void setFocusRobots(std::vector<int> robots);
    void setHeatMapLeg(Leg leg);
    Leg heatMapLeg() const { return heatMapLeg_; }
    void setLayers(ArenaLayers layers);
    void setLayerVisible(ArenaLayer layer, bool visible);
    ArenaLayers layers() const { return layers_; }

    void setTool(MazeTool tool) { tool_ = tool; }
    MazeTool tool() const { return tool_; }
    void setHomeRobot(int robot) { homeRobot_ = robot; }
    void setEditingEnabled(bool enabled);
    bool editingEnabled() const { return editingEnabled_; }

    // Ground metres -> widget pixels as currently drawn (the camera image's mapping in camera
    // mode), through the homography alone: exact unless the camera has a lens.
    QTransform groundToWidget() const;
    // The same with the camera's lens: what the overlay is drawn through.
    GroundToDevice groundToDevice() const;
    std::optional<Cell> cellAt(QPointF widgetPos) const;
    bool cameraMode() const { return !frame_.isNull() && groundMap_.has_value(); }
    // Camera image pixels -> widget pixels (fit and the user's zoom and pan); identity without a
    // frame.
    QTransform imageToWidget() const;
    const QImage& cameraFrame() const { return frame_; }

    // Click-to-calibrate: while set, left clicks on the camera image emit imagePointClicked and the
    // overlay (points, residuals, reprojected grid, prompt) replaces the maze overlay.
    void setCalibrationOverlay(std::optional<CalibrationOverlay> overlay);
    bool calibrating() const { return calibration_.has_value(); }

    // Where a calibration point's label (number and residual) of `size` goes for a point at widget
    // position `point`: beside the point, always wholly inside `bounds` (the widget's rect).
    static QRectF calibrationLabelRect(QPointF point, QSizeF size, QRectF bounds);

    QSize sizeHint() const override { return {720, 560}; }

    // Zoom (issue 27: on a 64x64 maze robots were 5 px dots). 1 is the whole maze (or camera
    // image) fitted to the view; the wheel zooms about the cursor, zoomBy and +/- about the centre.
    double zoom() const { return zoom_; }
    void zoomBy(double factor);
    static constexpr double kMinZoom = 0.25, kMaxZoom = 40.0;
    // Follow a robot: its drawn position stays at the view's centre (before a run, its planned
    // home), at a zoom where a cell is at least kFollowCellPx wide; the wheel and +/- still zoom,
    // a pan (middle button or Ctrl+drag) or resetZoom ends it.
    void setFollowRobot(std::optional<int> robot);
    std::optional<int> followRobot() const { return follow_; }
    static constexpr double kFollowCellPx = 28;
    // A robot's disc is drawn at least this radius whatever the cell size.
    static constexpr double kMinRobotRadiusPx = 8;
    // The small toolbar the view owns (top right): zoom out, zoom in, fit, follow.
    QToolBar* viewBar() const { return bar_; }
    // The same actions as a menu (also the context menu of the Look tool).
    QMenu* viewMenu();

public slots:
    // Camera mode starts once both a frame and a ground map are set; an empty image returns to
    // top-down. A ground map with a lens bends the overlay the way the lens bends the floor.
    void setCameraFrame(const QImage& frame);
    // The camera has stopped delivering (issue 27): its last frame stays, washed grey and marked
    // NOT LIVE with `why`, so that it is not taken for the arena as it is now.
    void setCameraLive(bool live, const QString& why = {});
    bool cameraLive() const { return cameraLive_; }
    void setGroundMap(const coopdyna::CameraGroundMap& imageToGround);
    void setHomography(const coopdyna::PlaneHomography& imageToGround);
    void clearHomography();
    void resetZoom();

signals:
    // A paint stroke (press, drag, release) is one edit: the document turns it into one undo step.
    void strokeStarted();
    void cellPainted(coopdyna::Cell cell, bool obstacle);
    void strokeFinished();
    void goalPicked(coopdyna::Cell cell);
    void homePicked(int robot, coopdyna::Cell cell);
    void hoveredCell(std::optional<coopdyna::Cell> cell);
    void imagePointClicked(QPointF imagePixel);
    // A click with an editing tool while editing is locked (a run is going): the window says why.
    void editRefused();

protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void leaveEvent(QEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void contextMenuEvent(QContextMenuEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;

private:
    QTransform baseTransform() const; // before the user's zoom and pan
    QTransform userTransform() const;
    // The pan in use: the user's, or the one that puts the followed robot at the centre.
    QPointF effectivePan() const;
    // The followed robot's ground point and where the unzoomed view draws it, if it is known.
    std::optional<QPointF> followedGround() const;
    std::optional<QPointF> followedBase() const;
    void buildViewBar();
    void fillFollowMenu(QMenu* menu);
    void stopFollowing();
    QTransform frameFit() const;
    void paintCalibration(QPainter& p);
    void paintFrame(QPainter& p);
    void paintNotLive(QPainter& p);
    void paintAt(QPointF pos);

    Maze maze_;
    TeamSnapshotPtr team_;
    std::vector<Cell> plannedHomes_;
    std::vector<int> focusRobots_{1};
    Leg heatMapLeg_ = Leg::Forward;
    ArenaLayers layers_ = kAllArenaLayers & ~ArenaLayers(ArenaLayer::EvaluationHeatMap);
    QImage frame_;
    bool cameraLive_ = true;
    QString notLiveWhy_;
    QImage scaledFrame_; // frame_ smoothly scaled to its size on screen
    qint64 scaledFrameKey_ = 0;
    std::optional<CameraGroundMap> groundMap_;
    std::optional<CalibrationOverlay> calibration_;

    double zoom_ = 1.0;
    QPointF pan_;
    std::optional<int> follow_;
    QToolBar* bar_ = nullptr;
    QToolButton* followButton_ = nullptr;
    QMenu* viewMenu_ = nullptr;
    std::optional<QPointF> panFrom_;

    MazeTool tool_ = MazeTool::None; // "Look": a stray click edits nothing
    int homeRobot_ = 1;
    bool editingEnabled_ = true;
    bool stroking_ = false;
    bool strokeObstacle_ = true;
    std::optional<Cell> lastPainted_;
};

} // namespace coopdyna
