// The robots table: one row per robot with its colour, leg, target, tracking and link state, rate
// and planning rate.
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
    TeamSnapshotPtr team_;
};

} // namespace coopdyna
