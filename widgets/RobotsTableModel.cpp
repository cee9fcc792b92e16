#include "RobotsTableModel.h"

#include "RobotColours.h"

#include <QColor>

namespace coopdyna {

namespace {
QString cellText(Cell c) {
    return QStringLiteral("(%1, %2)").arg(c.row).arg(c.col);
}
} // namespace

RobotsTableModel::RobotsTableModel(QObject* parent) : QAbstractTableModel(parent) {}

void RobotsTableModel::setTeam(TeamSnapshotPtr team) {
    const int before = rowCount();
    const int after = team ? static_cast<int>(team->robots.size()) : 0;
    if (before != after) {
        beginResetModel();
        team_ = std::move(team);
        endResetModel();
        return;
    }
    team_ = std::move(team);
    if (after > 0) emit dataChanged(index(0, 0), index(after - 1, ColumnCount - 1));
}

int RobotsTableModel::rowCount(const QModelIndex& parent) const {
    return parent.isValid() || !team_ ? 0 : static_cast<int>(team_->robots.size());
}

int RobotsTableModel::columnCount(const QModelIndex& parent) const {
    return parent.isValid() ? 0 : ColumnCount;
}

QVariant RobotsTableModel::data(const QModelIndex& index, int role) const {
    if (!team_ || !index.isValid() || index.row() >= rowCount()) return {};
    const RobotSnapshot& r = team_->robots[static_cast<std::size_t>(index.row())];
    if (role == Qt::DecorationRole && index.column() == Colour) return robotColour(r.id);
    if (role == Qt::ForegroundRole && ((index.column() == Tracking && r.tracked && !*r.tracked) ||
                                       (index.column() == Link && r.linkUp && !*r.linkUp)))
        return QColor(198, 40, 40);
    if (role == Qt::TextAlignmentRole &&
        (index.column() == Rate || index.column() == Trial || index.column() == Planning))
        return int(Qt::AlignRight | Qt::AlignVCenter);
    if (role != Qt::DisplayRole) return {};
    switch (index.column()) {
    case Id:
        return r.id;
    case Colour:
        return robotColourName(r.id);
    case Leg:
        return r.finished ? tr("done")
                          : (r.leg == coopdyna::Leg::Forward ? tr("forward (to goal)")
                                                             : tr("back (home)"));
    case Trial:
        return r.trial;
    case Position:
        return cellText(r.position);
    case Target:
        return r.finished ? tr("—") : r.target ? cellText(*r.target) : tr("goal unknown");
    // The grid executor has neither a camera nor a radio: the rig fills these in.
    case Tracking:
        return !r.tracked ? tr("n/a (grid)") : *r.tracked ? tr("tracked") : tr("LOST");
    case Link:
        return !r.linkUp ? tr("n/a (grid)") : *r.linkUp ? tr("up") : tr("DOWN");
    case Command:
        return r.lastCommand.empty() ? tr("—") : QString::fromStdString(r.lastCommand);
    case Rate:
        // On the rig: this robot's fresh tracked poses per second (its closed-loop control rate);
        // on the grid: real steps per second.
        if (team_->rig)
            return r.posesPerSecond ? tr("%1 poses/s").arg(*r.posesPerSecond, 0, 'f', 1) : tr("—");
        return tr("%1 steps/s").arg(r.stepsPerSecond, 0, 'f', r.stepsPerSecond < 10 ? 1 : 0);
    case Planning:
        // Hypothetical steps per wall second (the rig; with --planning auto the drive time's).
        if (!r.planningPerSecond) return tr("—");
        if (*r.planningPerSecond >= 1e6)
            return tr("%1 M steps/s").arg(*r.planningPerSecond / 1e6, 0, 'f', 1);
        if (*r.planningPerSecond >= 1e4)
            return tr("%1 k steps/s").arg(*r.planningPerSecond / 1e3, 0, 'f', 0);
        return tr("%1 steps/s").arg(*r.planningPerSecond, 0, 'f', 0);
    case Stale: {
        const StaleKnowledge stale = staleKnowledge(r, team_->maze);
        if (stale.count() == 0) return QStringLiteral("0");
        return tr("%1 (%2 blocked, %3 free)")
            .arg(stale.count())
            .arg(stale.believedBlocked.size())
            .arg(stale.believedFree.size());
    }
    }
    return {};
}

QVariant RobotsTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
    switch (section) {
    case Id:
        return tr("Robot");
    case Colour:
        return tr("Colour");
    case Leg:
        return tr("Leg");
    case Trial:
        return tr("Trial");
    case Position:
        return tr("Cell");
    case Target:
        return tr("Target");
    case Tracking:
        return tr("Tracking");
    case Link:
        return tr("Link");
    case Command:
        return tr("Last command");
    case Rate:
        return tr("Rate");
    case Planning:
        return tr("Planning");
    case Stale:
        return tr("Map wrong");
    }
    return {};
}

} // namespace coopdyna
