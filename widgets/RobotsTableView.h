// The robots table as the window shows it: the columns an operator watches (robot, tracking, link,
// last command, rate, planning, map wrong) first and visible at the dock's default width, the
// others behind them or hidden, chosen from the header's context menu (issue 27).
#pragma once

#include <QList>
#include <QTableView>

class QMenu;

namespace coopdyna {

class RobotsTableModel;

class RobotsTableView : public QTableView {
    Q_OBJECT
public:
    explicit RobotsTableView(RobotsTableModel* model, QWidget* parent = nullptr);

    // The model's columns in the order shown: the watched ones first.
    static QList<int> displayOrder();
    // The columns that must be visible at the default size (and cannot be hidden).
    static QList<int> importantColumns();
    // Hidden until the operator shows them: the colour (the robot column has the swatch, its
    // tooltip the name), the cell and the target (both drawn on the arena), the leg and the trial
    // (each world model's header says them, the status bar the team's trial).
    static QList<int> defaultHiddenColumns();

    // Shows or hides a model column; the choice is kept in the settings (robots/hidden-columns).
    void setColumnShown(int column, bool shown);
    // The header's context menu: one checkable entry per column.
    QMenu* columnsMenu();

private:
    void saveHidden() const;

    QMenu* columnsMenu_ = nullptr;
};

} // namespace coopdyna
