#include "WorldModelsPanel.h"

#include "WorldModelView.h"

#include <QDialog>
#include <QGridLayout>
#include <QLabel>
#include <QScrollArea>
#include <QVBoxLayout>

namespace coopdyna {

WorldModelsPanel::WorldModelsPanel(QWidget* parent) : QWidget(parent) {
    auto* layout = new QVBoxLayout(this);
    layout->setContentsMargins(4, 4, 4, 4);
    auto* scroll = new QScrollArea;
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    auto* inner = new QWidget;
    grid_ = new QGridLayout(inner);
    grid_->setContentsMargins(0, 0, 0, 0);
    scroll->setWidget(inner);
    empty_ =
        new QLabel(tr("Each robot's world model appears here when a run starts: what it knows of "
                      "the maze, its policy arrows and an evaluation function."));
    empty_->setWordWrap(true);
    empty_->setAlignment(Qt::AlignCenter);
    empty_->setEnabled(false);
    layout->addWidget(empty_);
    layout->addWidget(scroll, 1);
}

void WorldModelsPanel::setHeatMap(std::optional<Leg> leg) {
    heatMap_ = leg;
    applyHeatMap();
}

void WorldModelsPanel::applyHeatMap() {
    for (WorldModelView* v : views_)
        v->setHeatMap(heatMap_);
    for (const auto& [robot, v] : large_)
        if (v) v->setHeatMap(heatMap_);
}

WorldModelView* WorldModelsPanel::view(int robot) const {
    for (WorldModelView* v : views_)
        if (v->robot() == robot) return v;
    return nullptr;
}

WorldModelView* WorldModelsPanel::enlarged(int robot) const {
    const auto it = large_.find(robot);
    return it == large_.end() ? nullptr : it->second.data();
}

void WorldModelsPanel::enlarge(int robot) {
    WorldModelView* v = enlarged(robot);
    if (!v) {
        auto* dialog = new QDialog(this);
        dialog->setAttribute(Qt::WA_DeleteOnClose);
        dialog->setWindowTitle(tr("Robot %1's world model").arg(robot));
        dialog->setObjectName(QStringLiteral("world-model-large-%1").arg(robot));
        auto* layout = new QVBoxLayout(dialog);
        v = new WorldModelView(robot);
        layout->addWidget(v);
        v->setHeatMap(heatMap_);
        v->setTeam(team_);
        dialog->resize(720, 680);
        large_[robot] = v;
    }
    QWidget* dialog = v->window();
    dialog->show();
    dialog->raise();
    dialog->activateWindow();
}

void WorldModelsPanel::setTeam(TeamSnapshotPtr team) {
    const int n = team ? static_cast<int>(team->robots.size()) : 0;
    if (n != viewCount()) {
        for (WorldModelView* v : views_)
            delete v;
        views_.clear();
        const int columns = n <= 2 ? 1 : 2;
        for (int r = 0; r < n; ++r) {
            auto* v = new WorldModelView(r + 1);
            connect(v, &WorldModelView::enlargeRequested, this, &WorldModelsPanel::enlarge);
            grid_->addWidget(v, r / columns, r % columns);
            views_.push_back(v);
        }
        grid_->setRowStretch(n, 1);
        applyHeatMap();
    }
    empty_->setVisible(views_.empty());
    team_ = team;
    for (WorldModelView* v : views_)
        v->setTeam(team);
    for (const auto& [robot, v] : large_)
        if (v) v->setTeam(team);
}

} // namespace coopdyna
