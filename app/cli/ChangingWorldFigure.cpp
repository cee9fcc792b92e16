#include "cli/ChangingWorldFigure.h"

#include "cli/CliSupport.h"
#include "cli/PlotCharts.h"
#include "experiment/GridExecutor.h"
#include "files/MazeFile.h"
#include "planners/DynaPiPlannerName.h"
#include "planners/DynaQPlanner.h"
#include "planners/DynaQPlusPlanner.h"

#include <QFile>
#include <QTextStream>
#include <algorithm>
#include <cstdio>

// The mazes travel inside the binary (resources/coopdyna.qrc).
static void initBookResources() {
    Q_INIT_RESOURCE(coopdyna);
}

namespace coopdyna::cli {

namespace {

Maze resourceMaze(const QString& file) {
    const MazeLoad load = loadMazeFile(QStringLiteral(":/coopdyna/mazes/") + file);
    if (!load.maze) throw std::runtime_error(load.error);
    return *load.maze;
}

struct Method {
    std::string key;   // for bookConfig
    QString label;     // the legend
    QString reference; // the reference curve's method name ("": none)
};

const std::vector<Method>& methods() {
    static const std::vector<Method> m{
        {"q", QStringLiteral("Dyna-Q"), QString::fromLatin1(kDynaQPlannerName)},
        {"q-plus", QStringLiteral("Dyna-Q+"), QString::fromLatin1(kDynaQPlusPlannerName)},
        {"pi", QStringLiteral("Dyna-PI"), {}},
        {"pi-bonus", QStringLiteral("Dyna-PI with bonus"), {}},
    };
    return m;
}

// step,cumulative_reward rows (studies/book-dyna-reference.py --curves).
std::vector<QPointF> readReference(const QString& path) {
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly | QIODevice::Text))
        throw BadInput(path.toStdString() + ": cannot read: " + f.errorString().toStdString());
    QTextStream in(&f);
    std::vector<QPointF> points;
    int line = 0;
    while (!in.atEnd()) {
        const QString row = in.readLine();
        if (++line == 1) continue; // the header
        const QStringList cells = row.split(',');
        bool okX = false, okY = false;
        const double x = cells.value(0).toDouble(&okX), y = cells.value(1).toDouble(&okY);
        if (cells.size() != 2 || !okX || !okY)
            throw BadInput(path.toStdString() + ":" + std::to_string(line) +
                           ": not 'step,cumulative_reward'");
        points.emplace_back(x, y);
    }
    return points;
}

} // namespace

BookExperiment bookExperiment(const QString& name) {
    initBookResources();
    BookExperiment e;
    e.name = name.toStdString();
    if (name == "blocking") {
        e.before = resourceMaze(QStringLiteral("blocking-maze.maze"));
        e.after = resourceMaze(QStringLiteral("blocking-maze-after.maze"));
        e.change = 1000;
        e.budget = 3000;
        e.planningSteps = 10;
        e.kappa = 1e-4;
    } else if (name == "shortcut") {
        e.before = resourceMaze(QStringLiteral("shortcut-maze.maze"));
        e.after = resourceMaze(QStringLiteral("shortcut-maze-after.maze"));
        e.change = 3000;
        e.budget = 6000;
        e.planningSteps = 50;
        e.kappa = 1e-3;
    } else {
        throw BadInput("'" + name.toStdString() +
                       "' is not one of the book's experiments: give "
                       "blocking or shortcut");
    }
    return e;
}

ExperimentConfig bookConfig(const BookExperiment& e, const std::string& method,
                            const std::string& qModel, int runs, std::uint64_t seed) {
    ExperimentConfig c;
    applyRulesPreset(RulesPreset::Project, c);
    c.mode = ExperimentMode::Dyna;
    c.robots = 1;
    c.trials = 1000000;
    c.runs = runs;
    c.seed = seed;
    c.stepBudget = e.budget;
    c.changes = {WorldChange{e.change, e.after, e.name + " after"}};
    DynaParameters& p = c.params;
    p.planningSteps = e.planningSteps;
    p.gamma = 0.95;
    p.autoGamma = false;
    p.stepCost = 0;
    if (method == "q" || method == "q-plus") {
        p.planner = method == "q" ? kDynaQPlannerName : kDynaQPlusPlannerName;
        p.alpha = 1;
        p.plannerOptions.set("epsilon", "0.1");
        p.plannerOptions.set("q-model", qModel);
        if (method == "q-plus") p.plannerOptions.set("kappa", numberText(e.kappa));
    } else {
        p.planner = kDynaPiPlannerName;
        if (method == "pi-bonus") p.plannerOptions.set("pi-bonus", numberText(e.kappa));
    }
    if (auto problem = validate(c)) throw std::logic_error("book config: " + *problem);
    return c;
}

std::vector<double> cumulativeReward(const BookExperiment& e, const ExperimentConfig& config) {
    std::vector<double> curve(static_cast<std::size_t>(e.budget) + 1, 0.0);
    for (int run = 1; run <= config.runs; ++run) {
        GridExecutor ex(e.before, config, run);
        std::vector<long> arrivals;
        ex.onLegEnded = [&](const LegRecord& leg) {
            if (leg.leg == Leg::Forward && !leg.capped) arrivals.push_back(ex.realSteps());
        };
        ex.runToEnd();
        std::size_t k = 0;
        for (long t = 0; t <= e.budget; ++t) {
            while (k < arrivals.size() && arrivals[k] <= t)
                ++k;
            curve[static_cast<std::size_t>(t)] += static_cast<double>(k) / config.runs;
        }
    }
    return curve;
}

std::string renderBookFigure(const BookExperiment& e, int runs, std::uint64_t seed,
                             const std::string& qModel, const QString& referenceDir,
                             const QString& out) {
    PlotSpec plot;
    plot.title = QStringLiteral("%1 maze (Sutton & Barto, Figure %2): n = %3, kappa = %4, %5 runs")
                     .arg(e.name == "blocking" ? "Blocking" : "Shortcut")
                     .arg(e.name == "blocking" ? "8.4" : "8.5")
                     .arg(e.planningSteps)
                     .arg(e.kappa)
                     .arg(runs);
    plot.xLabel = QStringLiteral("time steps (the maze changes at %1)").arg(e.change);
    plot.yLabel = QStringLiteral("cumulative reward");
    const long points[] = {e.budget / 3, 2 * e.budget / 3, e.budget};
    char line[256];
    std::snprintf(line, sizeof line, "%s maze, %d runs from seed %llu, q-model %s\nmethod",
                  e.name.c_str(), runs, static_cast<unsigned long long>(seed), qModel.c_str());
    std::string table = line;
    for (long p : points)
        table += "\tstep " + std::to_string(p);
    table += "\n";
    int colour = 0;
    for (const Method& m : methods()) {
        const ExperimentConfig c = bookConfig(e, m.key, qModel, runs, seed);
        const std::vector<double> curve = cumulativeReward(e, c);
        PlotSeries s{m.label, {}, seriesColour(colour)};
        for (long t = 0; t <= e.budget; t += 10)
            s.points.emplace_back(static_cast<double>(t), curve[static_cast<std::size_t>(t)]);
        plot.series.push_back(s);
        table += m.label.toStdString();
        for (long p : points) {
            std::snprintf(line, sizeof line, "\t%.2f", curve[static_cast<std::size_t>(p)]);
            table += line;
        }
        table += "\n";
        if (!referenceDir.isEmpty() && !m.reference.isEmpty()) {
            const QString path = referenceDir + QStringLiteral("/book-%1-%2.csv")
                                                    .arg(QString::fromStdString(e.name))
                                                    .arg(m.reference);
            plot.series.push_back({m.label + QStringLiteral(" (book reference)"),
                                   readReference(path), seriesColour(colour), Qt::DashLine});
        }
        ++colour;
    }
    savePng(renderPlots({plot}, 1, QSize(900, 560)), out);
    return table;
}

} // namespace coopdyna::cli
