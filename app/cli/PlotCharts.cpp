#include "cli/PlotCharts.h"

#include <QApplication>
#include <QDir>
#include <QFileInfo>
#include <QGridLayout>
#include <QPainter>
#include <QWidget>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QLogValueAxis>
#include <QtCharts/QScatterSeries>
#include <QtCharts/QValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace coopdyna::cli {

namespace {

QAbstractAxis* makeAxis(bool log, double lo, double hi, const QString& label, bool xAxis) {
    if (log) {
        auto* axis = new QLogValueAxis;
        axis->setBase(xAxis ? 2.0 : 10.0);
        axis->setLabelFormat("%.0f");
        const double base = axis->base();
        axis->setRange(std::pow(base, std::floor(std::log(lo) / std::log(base))),
                       std::pow(base, std::ceil(std::log(hi) / std::log(base) - 1e-9)));
        axis->setMinorTickCount(xAxis ? 0 : 8);
        axis->setTitleText(label);
        return axis;
    }
    auto* axis = new QValueAxis;
    axis->setRange(lo, hi);
    axis->setTitleText(label);
    if (xAxis && hi - lo >= 2 && hi - lo <= 12 && std::floor(lo) == lo && std::floor(hi) == hi) {
        axis->setTickCount(static_cast<int>(hi - lo) + 1); // one tick per trial
        axis->setLabelFormat("%.0f");
    } else {
        axis->setTickCount(6);
        axis->applyNiceNumbers(); // round tick values
        axis->setLabelFormat("%g");
    }
    return axis;
}

QChart* makeChart(const PlotSpec& spec) {
    auto* chart = new QChart; // owned by its QChartView
    chart->setTitle(spec.title);
    QFont titleFont = chart->titleFont();
    titleFont.setPointSizeF(titleFont.pointSizeF() * 1.15);
    titleFont.setBold(true);
    chart->setTitleFont(titleFont);
    chart->legend()->setAlignment(Qt::AlignBottom);
    chart->setAnimationOptions(QChart::NoAnimation);

    double xLo = std::numeric_limits<double>::max(), xHi = -xLo, yLo = xLo, yHi = -xLo;
    for (const PlotSeries& s : spec.series)
        for (const QPointF& p : s.points) {
            if ((spec.logX && p.x() <= 0) || (spec.logY && p.y() <= 0)) continue;
            xLo = std::min(xLo, p.x());
            xHi = std::max(xHi, p.x());
            yLo = std::min(yLo, p.y());
            yHi = std::max(yHi, p.y());
        }
    if (xLo > xHi) {
        xLo = 0;
        xHi = 1;
        yLo = 0;
        yHi = 1;
    }
    if (xHi == xLo) xHi = xLo + 1;
    const double yMin = spec.yMin.value_or(spec.logY ? yLo : std::min(0.0, yLo));
    const double yMax = spec.logY ? yHi : std::max(yHi, yMin + 1e-9);
    QAbstractAxis* x = makeAxis(spec.logX, xLo, xHi, spec.xLabel, true);
    QAbstractAxis* y = makeAxis(spec.logY, yMin, std::max(yMax, yMin + 1e-9), spec.yLabel, false);
    chart->addAxis(x, Qt::AlignBottom);
    chart->addAxis(y, Qt::AlignLeft);

    for (const PlotSeries& s : spec.series) {
        auto* line = new QLineSeries;
        line->setName(s.name);
        QPen pen(s.colour);
        pen.setWidthF(2.2);
        pen.setStyle(s.style);
        line->setPen(pen);
        line->setPointsVisible(true);
        for (const QPointF& p : s.points)
            if (!(spec.logX && p.x() <= 0) && !(spec.logY && p.y() <= 0)) line->append(p);
        chart->addSeries(line);
        line->attachAxis(x);
        line->attachAxis(y);
    }
    return chart;
}

} // namespace

QColor seriesColour(int i) {
    static const QColor palette[] = {
        QColor(31, 119, 180),  QColor(214, 39, 40), QColor(44, 160, 44),   QColor(255, 127, 14),
        QColor(148, 103, 189), QColor(140, 86, 75), QColor(227, 119, 194), QColor(127, 127, 127)};
    return palette[static_cast<std::size_t>(i) % std::size(palette)];
}

QImage renderPlots(const std::vector<PlotSpec>& plots, int columns, QSize cell) {
    if (!qobject_cast<QApplication*>(QCoreApplication::instance()))
        throw std::logic_error("renderPlots needs a QApplication");
    columns = std::max(1, columns);
    const int rows = (static_cast<int>(plots.size()) + columns - 1) / columns;
    QWidget page;
    page.setAttribute(Qt::WA_DontShowOnScreen);
    auto* grid = new QGridLayout(&page); // owned by the page
    grid->setContentsMargins(0, 0, 0, 0);
    grid->setSpacing(0);
    for (std::size_t i = 0; i < plots.size(); ++i) {
        auto* view = new QChartView(makeChart(plots[i]), &page);
        view->setRenderHint(QPainter::Antialiasing);
        view->setFixedSize(cell);
        grid->addWidget(view, static_cast<int>(i) / columns, static_cast<int>(i) % columns);
    }
    page.setFixedSize(cell.width() * columns, cell.height() * std::max(1, rows));
    page.setStyleSheet("background: white");
    page.show();
    QApplication::processEvents(); // lays the charts out before they are painted
    return page.grab().toImage().convertToFormat(QImage::Format_RGB32);
}

void savePng(const QImage& image, const QString& path) {
    const QFileInfo info(path);
    if (!info.absoluteDir().exists() && !QDir().mkpath(info.absolutePath()))
        throw std::runtime_error(path.toStdString() + ": cannot create its folder");
    if (!image.save(path, "PNG"))
        throw std::runtime_error(path.toStdString() + ": cannot write the PNG");
}

} // namespace coopdyna::cli
