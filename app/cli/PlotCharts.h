// Line charts drawn with Qt Charts offscreen into one image: the plotting layer of `figure`.
#pragma once

#include <QColor>
#include <QImage>
#include <QPointF>
#include <QSize>
#include <QString>
#include <optional>
#include <vector>

namespace coopdyna::cli {

struct PlotSeries {
    QString name;
    std::vector<QPointF> points;
    QColor colour;
    Qt::PenStyle style = Qt::SolidLine;
};

struct PlotSpec {
    QString title;
    QString xLabel;
    QString yLabel;
    std::vector<PlotSeries> series;
    bool logX = false;          // e.g. robot counts 1, 2, 4, 8, 16
    bool logY = false;          // steps that fall by orders of magnitude over the trials
    std::optional<double> yMin; // default: 0 on a linear axis
};

// The charts in a grid of `columns` columns, each of `cell` pixels (needs a QApplication).
QImage renderPlots(const std::vector<PlotSpec>& plots, int columns, QSize cell);

// A distinct colour for the i-th series (0-based).
QColor seriesColour(int i);

// Writes `image` as PNG; throws std::runtime_error naming the file on failure.
void savePng(const QImage& image, const QString& path);

} // namespace coopdyna::cli
