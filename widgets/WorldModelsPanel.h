// The world models of all robots side by side, with the choice of evaluation function to show.
#pragma once

#include "TeamSnapshot.h"

#include <QWidget>
#include <vector>

class QComboBox;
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

private:
    void applyHeatMap();

    QComboBox* heatMap_;
    QGridLayout* grid_;
    QLabel* empty_;
    std::vector<WorldModelView*> views_; // owned by the Qt parent
};

} // namespace coopdyna
