#include "cli/StudyFigures.h"

#include "cli/CliSupport.h"
#include "cli/PlotCharts.h"

#include <QDir>
#include <QFile>
#include <QTextStream>
#include <algorithm>
#include <cstdio>
#include <limits>
#include <set>

namespace coopdyna::cli {

namespace {

constexpr const char* kColumns[] = {"maze",   "rows",  "cols",  "mode",     "planner",
                                    "robots", "gamma", "loss",  "run",      "robot",
                                    "trial",  "leg",   "steps", "deadlocks"};

using GroupKey = std::tuple<std::string, int, int, std::string, double, double, int>;

struct Sums {
    StudyGroup group;
    std::map<int, std::pair<double, int>> legSteps; // trial -> (sum of leg steps, legs)
    std::map<int, std::pair<double, int>>
        trialDeadlocks;                     // trial -> (sum of deadlocks, forward legs)
    std::map<int, double> fastestFirstTrip; // run -> the fastest robot's first trip
    std::set<int> runs;
    double firstTripSum = 0;
    int firstTrips = 0;
};

double number(const QString& field, const QString& where) {
    bool ok = false;
    const double v = field.toDouble(&ok);
    if (!ok)
        throw BadInput(where.toStdString() + ": '" + field.toStdString() + "' is not a number");
    return v;
}

QString sizeLabel(const StudyGroup& g) {
    return QStringLiteral("%1×%2").arg(g.rows).arg(g.cols);
}

// The groups of one maze (label) and loss, by robot count.
std::map<int, const StudyGroup*> byRobots(const std::vector<StudyGroup>& groups,
                                          const std::string& maze, double loss) {
    std::map<int, const StudyGroup*> out;
    for (const StudyGroup& g : groups)
        if (g.maze == maze && g.loss == loss) out[g.robots] = &g;
    return out;
}

// The one-robot baseline of a maze: loss means nothing to a robot alone, so any loss will do.
const StudyGroup* baseline(const std::vector<StudyGroup>& groups, const std::string& maze) {
    const StudyGroup* best = nullptr;
    for (const StudyGroup& g : groups)
        if (g.maze == maze && g.robots == 1 && (!best || g.loss < best->loss)) best = &g;
    return best;
}

} // namespace

std::vector<StudyGroup> readStudy(const QStringList& csvFiles) {
    std::map<GroupKey, Sums> sums;
    for (const QString& path : csvFiles) {
        QFile file(path);
        if (!file.open(QIODevice::ReadOnly | QIODevice::Text))
            throw BadInput(path.toStdString() +
                           ": cannot read: " + file.errorString().toStdString());
        QTextStream in(&file);
        const QStringList header = in.readLine().split(',');
        std::map<std::string, int> col;
        for (const char* name : kColumns) {
            const int i = static_cast<int>(header.indexOf(QString::fromLatin1(name)));
            if (i < 0)
                throw BadInput(path.toStdString() + ":1: no column '" + name +
                               "' (not a sweep CSV)");
            col[name] = i;
        }
        int lineNo = 1;
        while (!in.atEnd()) {
            const QString line = in.readLine();
            ++lineNo;
            if (line.trimmed().isEmpty()) continue;
            const QStringList f = line.split(',');
            const QString where = path + ":" + QString::number(lineNo);
            if (f.size() != header.size())
                throw BadInput(where.toStdString() + ": expected " + std::to_string(header.size()) +
                               " fields");
            auto num = [&](const char* name) { return number(f[col[name]], where); };
            const QString mode = f[col["mode"]];
            if (mode == "dyna") continue; // the study compares the symmetric algorithms
            const int robots = static_cast<int>(num("robots"));
            const GroupKey key{f[col["maze"]].toStdString(),
                               static_cast<int>(num("rows")),
                               static_cast<int>(num("cols")),
                               f[col["planner"]].toStdString(),
                               num("gamma"),
                               num("loss"),
                               robots};
            Sums& s = sums[key];
            s.group.maze = std::get<0>(key);
            s.group.rows = std::get<1>(key);
            s.group.cols = std::get<2>(key);
            s.group.planner = std::get<3>(key);
            s.group.gamma = std::get<4>(key);
            s.group.loss = std::get<5>(key);
            s.group.robots = robots;
            const int run = static_cast<int>(num("run")), trial = static_cast<int>(num("trial"));
            const double steps = num("steps"), deadlocks = num("deadlocks");
            const bool forward = f[col["leg"]] == "forward";
            s.runs.insert(run);
            auto& ls = s.legSteps[trial];
            ls.first += steps;
            ++ls.second;
            auto& td = s.trialDeadlocks[trial];
            td.first += deadlocks;
            if (forward) ++td.second;
            if (forward && trial == 1) {
                s.firstTripSum += steps;
                ++s.firstTrips;
                auto [it, fresh] = s.fastestFirstTrip.emplace(run, steps);
                if (!fresh) it->second = std::min(it->second, steps);
            }
        }
    }
    std::vector<StudyGroup> groups;
    for (auto& [key, s] : sums) {
        StudyGroup g = s.group;
        g.runs = static_cast<int>(s.runs.size());
        const int trials = s.legSteps.empty() ? 0 : s.legSteps.rbegin()->first;
        for (int t = 1; t <= trials; ++t) {
            const auto ls = s.legSteps.count(t) ? s.legSteps[t] : std::pair<double, int>{0, 0};
            const auto td =
                s.trialDeadlocks.count(t) ? s.trialDeadlocks[t] : std::pair<double, int>{0, 0};
            g.stepsPerTrial.push_back(ls.second ? ls.first / ls.second : 0);
            g.deadlocksPerTrial.push_back(td.second ? td.first / td.second : 0);
        }
        g.firstTrip = s.firstTrips ? s.firstTripSum / s.firstTrips : 0;
        double fastest = 0;
        for (const auto& [run, steps] : s.fastestFirstTrip)
            fastest += steps;
        g.teamFirstTrip = s.fastestFirstTrip.empty()
                              ? 0
                              : fastest / static_cast<double>(s.fastestFirstTrip.size());
        groups.push_back(std::move(g));
    }
    std::sort(groups.begin(), groups.end(), [](const StudyGroup& a, const StudyGroup& b) {
        return std::tie(a.rows, a.cols, a.maze, a.loss, a.robots) <
               std::tie(b.rows, b.cols, b.maze, b.loss, b.robots);
    });
    if (groups.empty()) throw BadInput("the CSV files hold no symmetric or cooperative legs");
    return groups;
}

QStringList renderStudyFigures(const QStringList& csvFiles, const QString& outDir,
                               const QString& prefix) {
    const std::vector<StudyGroup> groups = readStudy(csvFiles);
    if (!QDir().mkpath(outDir)) throw BadInput(outDir.toStdString() + ": cannot create the folder");

    std::printf("maze\tsize\tgamma\tloss\trobots\truns\tfirst_trip\tteam_first_trip\tspeedup\tteam_"
                "speedup\t"
                "deadlocks_per_trial\tsteps_per_trial\n");
    for (const StudyGroup& g : groups) {
        const StudyGroup* base = baseline(groups, g.maze);
        double dead = 0;
        for (double d : g.deadlocksPerTrial)
            dead += d;
        if (!g.deadlocksPerTrial.empty()) dead /= static_cast<double>(g.deadlocksPerTrial.size());
        std::string steps;
        for (double v : g.stepsPerTrial)
            steps += (steps.empty() ? "" : " ") + std::to_string(static_cast<long>(v + 0.5));
        std::printf("%s\t%dx%d\t%.3g\t%.3g\t%d\t%d\t%.0f\t%.0f\t%.2f\t%.2f\t%.2f\t%s\n",
                    g.maze.c_str(), g.rows, g.cols, g.gamma, g.loss, g.robots, g.runs, g.firstTrip,
                    g.teamFirstTrip, base && g.firstTrip > 0 ? base->firstTrip / g.firstTrip : 0.0,
                    base && g.teamFirstTrip > 0 ? base->firstTrip / g.teamFirstTrip : 0.0, dead,
                    steps.c_str());
    }

    // The mazes in order of size, with their smallest loss (the study's main condition).
    std::vector<std::pair<std::string, double>> mazes;
    for (const StudyGroup& g : groups) {
        auto it = std::find_if(mazes.begin(), mazes.end(),
                               [&](const auto& m) { return m.first == g.maze; });
        if (it == mazes.end())
            mazes.emplace_back(g.maze, g.loss);
        else
            it->second = std::min(it->second, g.loss);
    }
    auto labelOf = [&](const std::string& maze) {
        for (const StudyGroup& g : groups)
            if (g.maze == maze) return sizeLabel(g) + QStringLiteral(" (γ %1)").arg(g.gamma);
        return QString::fromStdString(maze);
    };

    auto sizeOf = [&](const std::string& maze) {
        for (const StudyGroup& g : groups)
            if (g.maze == maze) return sizeLabel(g);
        return QString::fromStdString(maze);
    };

    QStringList written;
    auto save = [&](const QImage& image, const QString& name) {
        const QString path = QDir(outDir).filePath(prefix + name);
        savePng(image, path);
        written << path;
    };

    // Steps per trial against trial, one chart per maze, one line per robot count.
    std::vector<PlotSpec> stepPlots;
    for (const auto& [maze, loss] : mazes) {
        PlotSpec spec{
            QStringLiteral("Steps per trial, %1, mean over runs and robots").arg(labelOf(maze)),
            QStringLiteral("trial"),
            QStringLiteral("steps per trial"),
            {},
            false,
            true,
            std::nullopt};
        int i = 0;
        for (const auto& [robots, g] : byRobots(groups, maze, loss)) {
            PlotSeries s{QStringLiteral("%1 robot%2").arg(robots).arg(robots == 1 ? "" : "s"),
                         {},
                         seriesColour(i++),
                         Qt::SolidLine};
            for (std::size_t t = 0; t < g->stepsPerTrial.size(); ++t)
                s.points.emplace_back(static_cast<double>(t + 1), g->stepsPerTrial[t]);
            spec.series.push_back(std::move(s));
        }
        stepPlots.push_back(std::move(spec));
    }
    const int columns = stepPlots.size() >= 4 ? 2 : static_cast<int>(stepPlots.size());
    save(renderPlots(stepPlots, columns, QSize(600, 420)), "steps.png");

    // Speed-up of the first trip (mean robot; first robot in) and deadlocks against robot count.
    PlotSpec speed{QStringLiteral("First-trip speed-up, mean robot"),
                   QStringLiteral("robots"),
                   QStringLiteral("first trip of 1 robot / of N robots"),
                   {},
                   true,
                   false,
                   std::nullopt};
    PlotSpec teamSpeed{QStringLiteral("First-trip speed-up, first robot in"),
                       QStringLiteral("robots"),
                       QStringLiteral("first trip of 1 robot / fastest of N"),
                       {},
                       true,
                       false,
                       std::nullopt};
    PlotSpec dead{QStringLiteral("Deadlocks per trial"),
                  QStringLiteral("robots"),
                  QStringLiteral("deadlocks per robot per trial"),
                  {},
                  true,
                  false,
                  std::nullopt};
    // Per 100 steps as well: larger mazes have longer trials, hence more deadlocks per trial.
    PlotSpec deadRate{QStringLiteral("Deadlocks per 100 steps"),
                      QStringLiteral("robots"),
                      QStringLiteral("deadlocks per 100 steps of a robot"),
                      {},
                      true,
                      false,
                      std::nullopt};
    int i = 0;
    for (const auto& [maze, loss] : mazes) {
        const StudyGroup* base = baseline(groups, maze);
        PlotSeries rate{labelOf(maze), {}, seriesColour(i), Qt::SolidLine};
        PlotSeries mean{labelOf(maze), {}, seriesColour(i), Qt::SolidLine};
        PlotSeries team{labelOf(maze), {}, seriesColour(i), Qt::SolidLine};
        PlotSeries d{labelOf(maze), {}, seriesColour(i), Qt::SolidLine};
        for (const auto& [robots, g] : byRobots(groups, maze, loss)) {
            if (base && g->firstTrip > 0)
                mean.points.emplace_back(robots, base->firstTrip / g->firstTrip);
            if (base && g->teamFirstTrip > 0)
                team.points.emplace_back(robots, base->firstTrip / g->teamFirstTrip);
            double sum = 0;
            for (double v : g->deadlocksPerTrial)
                sum += v;
            if (!g->deadlocksPerTrial.empty())
                d.points.emplace_back(robots,
                                      sum / static_cast<double>(g->deadlocksPerTrial.size()));
            // stepsPerTrial is a mean over the legs: a trial has two of them.
            double steps = 0;
            for (double v : g->stepsPerTrial)
                steps += 2 * v;
            if (steps > 0) rate.points.emplace_back(robots, 100 * sum / steps);
        }
        speed.series.push_back(std::move(mean));
        teamSpeed.series.push_back(std::move(team));
        dead.series.push_back(std::move(d));
        deadRate.series.push_back(std::move(rate));
        ++i;
    }
    save(renderPlots({speed, teamSpeed}, 2, QSize(640, 480)), "speedup.png");
    save(renderPlots({dead, deadRate}, 2, QSize(640, 480)), "deadlocks.png");

    // Channel loss against speed-up, for every maze and team whose data vary the loss.
    PlotSpec lossPlot{QStringLiteral("Channel loss against the first trip's speed-up"),
                      QStringLiteral("probability that a message is lost"),
                      QStringLiteral("first trip of 1 robot / of N robots"),
                      {},
                      false,
                      false,
                      std::nullopt};
    i = 0;
    for (const auto& [maze, unused] : mazes) {
        const StudyGroup* base = baseline(groups, maze);
        std::map<int, std::pair<PlotSeries, PlotSeries>>
            lines; // robots -> (mean robot, first robot in)
        for (const StudyGroup& g : groups)
            if (g.maze == maze && g.robots > 1 && base && g.firstTrip > 0 && g.teamFirstTrip > 0) {
                lines[g.robots].first.points.emplace_back(g.loss, base->firstTrip / g.firstTrip);
                lines[g.robots].second.points.emplace_back(g.loss,
                                                           base->firstTrip / g.teamFirstTrip);
            }
        for (auto& [robots, pair] : lines) {
            if (pair.first.points.size() < 2) continue;
            const QColor colour = seriesColour(i++);
            for (PlotSeries* s : {&pair.first, &pair.second}) {
                const bool meanRobot = s == &pair.first;
                s->name =
                    QStringLiteral("%1, %2 robots, %3")
                        .arg(sizeOf(maze))
                        .arg(robots)
                        .arg(meanRobot ? QStringLiteral("mean robot") : QStringLiteral("first in"));
                s->colour = colour;
                s->style = meanRobot ? Qt::SolidLine : Qt::DashLine;
                std::sort(s->points.begin(), s->points.end(),
                          [](QPointF a, QPointF b) { return a.x() < b.x(); });
                lossPlot.series.push_back(std::move(*s));
            }
        }
    }
    if (!lossPlot.series.empty()) save(renderPlots({lossPlot}, 1, QSize(900, 560)), "loss.png");
    return written;
}

} // namespace coopdyna::cli
