#include "cli/CurvesFigure.h"

#include "cli/CliSupport.h"
#include "cli/CsvHeader.h"
#include "cli/PlotCharts.h"

#include <QFile>
#include <algorithm>
#include <cstdio>
#include <map>

namespace coopdyna::cli {

Curve readCurve(const QString& csvPath, const QString& label) {
    QFile file(csvPath);
    const CsvHeader header(file, csvPath, "an `experiment --csv` file?");
    auto col = [&](const char* name) { return header.column(name); };
    const int cRun = col("run"), cTrial = col("trial"), cSteps = col("steps");
    std::map<int, std::pair<double, int>> trials; // trial -> (steps, legs)
    std::map<int, bool> runs;
    int line = 1;
    while (!file.atEnd()) {
        ++line;
        const QByteArray text = file.readLine().trimmed();
        if (text.isEmpty()) continue;
        const QList<QByteArray> f = text.split(',');
        bool okRun = false, okTrial = false, okSteps = false;
        const int run = f.size() == header.size() ? f[cRun].toInt(&okRun) : 0;
        const int trial = f.size() == header.size() ? f[cTrial].toInt(&okTrial) : 0;
        const double steps = f.size() == header.size() ? f[cSteps].toDouble(&okSteps) : 0;
        if (!okRun || !okTrial || !okSteps || trial < 1 || steps < 0)
            throw BadInput(csvPath.toStdString() + ":" + std::to_string(line) +
                           ": not a row of run, trial and steps: '" + text.toStdString() + "'");
        auto& [sum, legs] = trials[trial];
        sum += steps;
        ++legs;
        runs[run] = true;
    }
    if (trials.empty()) throw BadInput(csvPath.toStdString() + ": no rows");
    Curve c;
    c.label = label;
    c.runs = static_cast<int>(runs.size());
    for (int t = 1; t <= trials.rbegin()->first; ++t) {
        const auto it = trials.find(t);
        if (it == trials.end()) break; // a curve ends at its first missing trial
        c.meanSteps.push_back(it->second.first / it->second.second);
    }
    return c;
}

std::string curvesTable(const std::vector<Curve>& curves, std::optional<double> shortest) {
    std::string out = "trial";
    std::size_t trials = 0;
    for (const Curve& c : curves) {
        out += "\t" + c.label.toStdString() + " (" + std::to_string(c.runs) + " runs)";
        trials = std::max(trials, c.meanSteps.size());
    }
    out += "\n";
    for (std::size_t t = 0; t < trials; ++t) {
        out += std::to_string(t + 1);
        for (const Curve& c : curves) {
            char cell[64] = "\t-";
            if (t < c.meanSteps.size()) {
                if (shortest && *shortest > 0)
                    std::snprintf(cell, sizeof cell, "\t%.1f (%.2fx)", c.meanSteps[t],
                                  c.meanSteps[t] / *shortest);
                else
                    std::snprintf(cell, sizeof cell, "\t%.1f", c.meanSteps[t]);
            }
            out += cell;
        }
        out += "\n";
    }
    return out;
}

void renderCurvesFigure(const std::vector<Curve>& curves, std::optional<double> shortest,
                        const QString& title, const QString& out) {
    // A label "PANEL: NAME" puts the curve in the chart PANEL (in order of first use).
    std::vector<QString> panels;
    std::vector<PlotSpec> plots;
    std::vector<std::size_t> trials;
    for (const Curve& c : curves) {
        const int colon = static_cast<int>(c.label.indexOf(QStringLiteral(": ")));
        const QString panel = colon >= 0 ? c.label.left(colon) : QString();
        const QString name = colon >= 0 ? c.label.mid(colon + 2) : c.label;
        auto it = std::find(panels.begin(), panels.end(), panel);
        if (it == panels.end()) {
            panels.push_back(panel);
            PlotSpec plot;
            plot.title = panel.isEmpty() ? title : title + QStringLiteral(": ") + panel;
            plot.xLabel = QStringLiteral("trial");
            plot.yLabel = QStringLiteral("steps per leg (log)");
            plot.logY = true;
            plots.push_back(plot);
            trials.push_back(0);
            it = panels.end() - 1;
        }
        const auto k = static_cast<std::size_t>(it - panels.begin());
        PlotSeries s{name, {}, seriesColour(static_cast<int>(plots[k].series.size()))};
        for (std::size_t t = 0; t < c.meanSteps.size(); ++t)
            s.points.emplace_back(static_cast<double>(t + 1), std::max(1.0, c.meanSteps[t]));
        trials[k] = std::max(trials[k], c.meanSteps.size());
        plots[k].series.push_back(s);
    }
    for (std::size_t k = 0; k < plots.size(); ++k)
        if (shortest && *shortest > 0 && trials[k] > 0)
            plots[k].series.push_back(
                {QStringLiteral("shortest path"),
                 {QPointF(1, *shortest), QPointF(static_cast<double>(trials[k]), *shortest)},
                 QColor(Qt::black),
                 Qt::DashLine});
    const int columns = plots.size() > 1 ? 2 : 1;
    savePng(renderPlots(plots, columns, QSize(720, 440)), out);
}

} // namespace coopdyna::cli
