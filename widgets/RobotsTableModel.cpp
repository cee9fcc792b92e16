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
    if (role == Qt::DecorationRole && (index.column() == Colour || index.column() == Id))
        return robotColour(r.id);
    if (role == Qt::ToolTipRole) return toolTip(index);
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
                          : (r.leg == coopdyna::Leg::Forward ? tr("to goal") : tr("to home"));
    case Trial:
        return r.trial;
    case Position:
        return cellText(r.position);
    case Target:
        return r.finished ? tr("—") : r.target ? cellText(*r.target) : tr("goal unknown");
    // The grid executor has neither a camera nor a radio: the rig fills these in.
    case Tracking:
        return !r.tracked ? tr("n/a") : *r.tracked ? tr("tracked") : tr("LOST");
    case Link:
        return !r.linkUp ? tr("n/a") : *r.linkUp ? tr("up") : tr("DOWN");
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
    case Stale:
        // The count; the tooltip says which way (the world model frames the cells).
        return QString::number(staleKnowledge(r, team_->maze).count());
    }
    return {};
}

QString RobotsTableModel::toolTip(const QModelIndex& index) const {
    const RobotSnapshot& r = team_->robots[static_cast<std::size_t>(index.row())];
    switch (index.column()) {
    case Id:
    case Colour:
        return tr("Robot %1 (%2)").arg(r.id).arg(robotColourName(r.id));
    case Leg:
        return r.finished ? tr("done: all its trials")
                          : (r.leg == coopdyna::Leg::Forward ? tr("forward leg (to the goal)")
                                                             : tr("back leg (home)"));
    case Tracking:
        if (!r.tracked) return tr("n/a: the grid executor has no camera");
        break;
    case Link:
        if (!r.linkUp) return tr("n/a: the grid executor has no radio");
        break;
    case Stale: {
        const StaleKnowledge stale = staleKnowledge(r, team_->maze);
        if (stale.count() == 0) return tr("Its map matches the world");
        return tr("%1 cells: %2 it believes blocked are free (green in its world model), %3 it "
                  "believes free are blocked (red)")
            .arg(stale.count())
            .arg(stale.believedBlocked.size())
            .arg(stale.believedFree.size());
    }
    default:
        break;
    }
    return data(index, Qt::DisplayRole).toString();
}

QVariant RobotsTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
    if (orientation != Qt::Horizontal) return {};
    if (role == Qt::ToolTipRole) {
        switch (section) {
        case Id:
            return tr("The robot, with its colour");
        case Leg:
            return tr("The leg it is on: to the goal (forward) or home (back)");
        case Position:
            return tr("The cell (row, column) it is in, as its agent sees it");
        case Target:
            return tr("The cell its leg must reach, (row, column)");
        case Tracking:
            return tr("Whether the camera's tracker finds its marker now (rig only)");
        case Link:
            return tr("Whether its radio link is up (rig only)");
        case Command:
            return tr("The last drive command sent to it");
        case Rate:
            return tr("On the rig: its fresh tracked poses per second (its own control rate); on "
                      "the grid: its real steps per second");
        case Planning:
            return tr("Its hypothetical (planning) steps per wall second");
        case Stale:
            return tr("Cells its world model has wrong since the maze changed during the run");
        default:
            return {};
        }
    }
    if (role != Qt::DisplayRole) return {};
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
        return tr("Map\nwrong"); // two lines: its numbers are narrow
    }
    return {};
}

} // namespace coopdyna
