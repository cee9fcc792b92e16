#include "RobotsTableView.h"

#include "RobotsTableModel.h"

#include <QHeaderView>
#include <QMenu>
#include <QSettings>

namespace coopdyna {

namespace {
const QString kHiddenKey = QStringLiteral("robots/hidden-columns");
} // namespace

QList<int> RobotsTableView::displayOrder() {
    using M = RobotsTableModel;
    return {M::Id,    M::Tracking, M::Link,  M::Command,  M::Rate,   M::Planning,
            M::Stale, M::Leg,      M::Trial, M::Position, M::Target, M::Colour};
}

QList<int> RobotsTableView::importantColumns() {
    using M = RobotsTableModel;
    return {M::Id, M::Tracking, M::Link, M::Command, M::Rate, M::Planning, M::Stale};
}

QList<int> RobotsTableView::defaultHiddenColumns() {
    using M = RobotsTableModel;
    return {M::Colour, M::Position, M::Target, M::Leg, M::Trial};
}

RobotsTableView::RobotsTableView(RobotsTableModel* model, QWidget* parent) : QTableView(parent) {
    setObjectName(QStringLiteral("robots-table"));
    setModel(model);
    verticalHeader()->hide();
    setSelectionBehavior(QAbstractItemView::SelectRows);
    setAlternatingRowColors(true);
    setTextElideMode(Qt::ElideRight); // the tooltip has the whole text
    QHeaderView* header = horizontalHeader();
    header->setSectionResizeMode(QHeaderView::ResizeToContents);
    header->setStretchLastSection(true);
    header->setSectionsMovable(true);
    const QList<int> order = displayOrder();
    for (int visual = 0; visual < order.size(); ++visual)
        header->moveSection(header->visualIndex(order[visual]), visual);
    QList<int> hidden = defaultHiddenColumns();
    QSettings settings;
    if (settings.contains(kHiddenKey)) {
        hidden.clear();
        for (const QVariant& v : settings.value(kHiddenKey).toList())
            hidden << v.toInt();
    }
    for (int c : hidden)
        if (!importantColumns().contains(c)) header->setSectionHidden(c, true);
    header->setContextMenuPolicy(Qt::CustomContextMenu);
    connect(header, &QHeaderView::customContextMenuRequested, this, [this](const QPoint& at) {
        columnsMenu()->popup(horizontalHeader()->mapToGlobal(at));
    });
    header->setToolTip(tr("Right-click to choose the columns"));
}

void RobotsTableView::setColumnShown(int column, bool shown) {
    if (!shown && importantColumns().contains(column)) return;
    horizontalHeader()->setSectionHidden(column, !shown);
    saveHidden();
}

void RobotsTableView::saveHidden() const {
    QVariantList hidden;
    for (int c = 0; c < model()->columnCount(); ++c)
        if (horizontalHeader()->isSectionHidden(c)) hidden << c;
    QSettings().setValue(kHiddenKey, hidden);
}

QMenu* RobotsTableView::columnsMenu() {
    if (!columnsMenu_) {
        columnsMenu_ = new QMenu(this);
        connect(columnsMenu_, &QMenu::aboutToShow, this, [this] {
            columnsMenu_->clear();
            for (int c : displayOrder()) {
                const QString name = model()->headerData(c, Qt::Horizontal).toString();
                QAction* a = columnsMenu_->addAction(name.simplified());
                a->setObjectName(QStringLiteral("robots-column-%1").arg(c));
                a->setCheckable(true);
                a->setChecked(!horizontalHeader()->isSectionHidden(c));
                a->setEnabled(!importantColumns().contains(c));
                connect(a, &QAction::toggled, this, [this, c](bool on) { setColumnShown(c, on); });
            }
        });
    }
    return columnsMenu_;
}

} // namespace coopdyna
