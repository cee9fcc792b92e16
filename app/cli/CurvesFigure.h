// Learning curves from `experiment --csv` files: steps per trial, one line per file (`figure
// curves`).
#pragma once

#include <QString>
#include <QStringList>
#include <optional>
#include <string>
#include <vector>

namespace coopdyna::cli {

// One CSV's curve: per trial the mean leg over runs, robots and both legs.
struct Curve {
    QString label;
    std::vector<double> meanSteps; // index trial - 1
    int runs = 0;
};

// Reads `run,robot,trial,leg,steps,...` rows (the header names the columns). A row that does not
// parse is bad input naming FILE:LINE; a file without rows too.
Curve readCurve(const QString& csvPath, const QString& label);

// The table the command prints: trial, then one column per curve (and its multiple of `shortest`).
std::string curvesTable(const std::vector<Curve>& curves, std::optional<double> shortest);

// Steps per trial on a log axis, the shortest path dashed; a label "PANEL: NAME" draws the curve
// in the chart PANEL (one chart per panel, two columns). Writes `out` (needs a QApplication).
void renderCurvesFigure(const std::vector<Curve>& curves, std::optional<double> shortest,
                        const QString& title, const QString& out);

} // namespace coopdyna::cli
