// The robots table: one row per robot with its colour, leg, target, tracking and link state, rate
// and planning rate, and how many cells its map has wrong since the world changed.
#pragma once

#include "TeamSnapshot.h"

#include <QAbstractTableModel>

namespace coopdyna {

class RobotsTableModel : public QAbstractTableModel {
    Q_OBJECT
public:
    enum Column {
        Id,
        Colour,
        Leg,
        Trial,
        Position,
        Target,
        Tracking,
        Link,
        Command,
        Rate,
        Planning,
        Stale, // cells its world model has wrong since the maze changed during the run (issue 29)
        ColumnCount
    };

    explicit RobotsTableModel(QObject* parent = nullptr);
    void setTeam(TeamSnapshotPtr team);

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation,
                        int role = Qt::DisplayRole) const override;

private:
    QString toolTip(const QModelIndex& index) const;

    TeamSnapshotPtr team_;
};

} // namespace coopdyna
