// The world models of all robots side by side, with the evaluation function the window chose; a
// double click shows one robot's model large in a window of its own.
#pragma once

#include "TeamSnapshot.h"

#include <QPointer>
#include <QWidget>
#include <map>
#include <vector>

class QGridLayout;
class QLabel;

namespace coopdyna {

class WorldModelView;

class WorldModelsPanel : public QWidget {
    Q_OBJECT
public:
    explicit WorldModelsPanel(QWidget* parent = nullptr);
    void setTeam(TeamSnapshotPtr team);
    int viewCount() const { return static_cast<int>(views_.size()); }
    // Which evaluation the models show as a heat map (nullopt: none); the window's one heat-map
    // selector sets it for the arena and here together.
    void setHeatMap(std::optional<Leg> leg);
    std::optional<Leg> heatMap() const { return heatMap_; }
    WorldModelView* view(int robot) const;
    // One robot's model in a window of its own (issue 27: thumbnails of a 64x64 maze are 2 px a
    // cell), resizable, following the team and the heat map like the thumbnails. Opened by a
    // double click on a thumbnail; null until then and after it is closed.
    void enlarge(int robot);
    WorldModelView* enlarged(int robot) const;

private:
    void applyHeatMap();

    std::optional<Leg> heatMap_ = Leg::Forward;
    QGridLayout* grid_;
    QLabel* empty_;
    std::vector<WorldModelView*> views_; // owned by the Qt parent
    TeamSnapshotPtr team_;
    std::map<int, QPointer<WorldModelView>> large_; // in dialogs that delete themselves on close
};

} // namespace coopdyna
