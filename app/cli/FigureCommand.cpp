#include "cli/FigureCommand.h"

#include "ArenaPainter.h"
#include "TeamSnapshot.h"
#include "cli/AblationFigure.h"
#include "cli/ChangingWorldFigure.h"
#include "cli/CliSupport.h"
#include "cli/CurvesFigure.h"
#include "cli/PlotCharts.h"
#include "cli/StudyFigures.h"
#include "experiment/GridExecutor.h"
#include "files/MazeFile.h"
#include "learning/SymmetricTransform.h"

#include <QApplication>
#include <QLoggingCategory>
#include <QPainter>
#include <cstdio>
#include <optional>
#include <stdexcept>

Q_LOGGING_CATEGORY(lcFigure, "coopdyna.cli.figure")

// The default mazes travel inside the binary (resources/coopdyna.qrc), so that `figure 1` works
// from any folder.
static void initFigureResources() {
    Q_INIT_RESOURCE(coopdyna);
}

namespace coopdyna::cli {

namespace {

constexpr int kFigure4PaperMaxSteps = 20000;

constexpr ArenaLayers kPolicyLayers =
    ArenaLayer::Grid | ArenaLayer::Obstacles | ArenaLayer::GoalAndHomes | ArenaLayer::PolicyArrows;
constexpr ArenaLayers kWorldModelLayers = ArenaLayer::Grid | ArenaLayer::Knowledge |
                                          ArenaLayer::GoalAndHomes | ArenaLayer::PolicyArrows |
                                          ArenaLayer::Robots;

std::vector<std::int8_t> arrowsOf(const PolicyTable& policy) {
    std::vector<std::int8_t> arrows(static_cast<std::size_t>(policy.shape().cellCount()), kNoArrow);
    for (int i = 0; i < policy.shape().cellCount(); ++i)
        if (const auto a = policy.arrow(i))
            arrows[static_cast<std::size_t>(i)] = static_cast<std::int8_t>(index(*a));
    return arrows;
}

// A one-robot snapshot for the painter: robot 1 with `policy`'s arrows and, if given, its world
// model.
TeamSnapshot snapshotOf(const Maze& maze, Cell home, Cell position, const PolicyTable& policy,
                        const WorldModel* model) {
    TeamSnapshot team;
    team.maze = maze;
    team.state = EngineState::Finished;
    RobotSnapshot r;
    r.id = 1;
    r.home = home;
    r.position = position;
    r.arrows = arrowsOf(policy);
    if (model) {
        const int cells = maze.shape().cellCount();
        r.knowledge.resize(static_cast<std::size_t>(cells));
        for (int i = 0; i < cells; ++i)
            r.knowledge[static_cast<std::size_t>(i)] =
                static_cast<std::uint8_t>(model->knowledge(i));
        r.knownGoal = model->goal();
    }
    team.robots.push_back(std::move(r));
    return team;
}

QImage paintScene(const Maze& maze, const TeamSnapshot& team, ArenaLayers layers, QSize size,
                  QTransform* mapping) {
    QImage image(size, QImage::Format_RGB32);
    image.fill(Qt::white);
    QPainter painter(&image);
    const QTransform t = ArenaPainter::fitTopDown(maze, QRectF(QPointF(0, 0), QSizeF(size)), 12);
    ArenaScene scene;
    scene.maze = &maze;
    scene.team = &team;
    scene.focusRobots = {1};
    scene.layers = layers;
    ArenaPainter::paint(painter, t, scene);
    if (mapping) *mapping = t;
    return image;
}

// Panels side by side, each under its title.
QImage sideBySide(const std::vector<std::pair<QString, QImage>>& panels) {
    constexpr int kTitle = 40;
    int width = 0, height = 0;
    for (const auto& [title, image] : panels) {
        width += image.width();
        height = std::max(height, image.height());
    }
    QImage page(width, height + kTitle, QImage::Format_RGB32);
    page.fill(Qt::white);
    QPainter p(&page);
    p.setRenderHint(QPainter::Antialiasing);
    QFont font = p.font();
    font.setPixelSize(18);
    font.setBold(true);
    p.setFont(font);
    p.setPen(QColor(30, 34, 44));
    int x = 0;
    for (const auto& [title, image] : panels) {
        p.drawText(QRect(x, 0, image.width(), kTitle), Qt::AlignCenter, title);
        p.drawImage(x, kTitle, image);
        x += image.width();
    }
    return page;
}

Maze loadMaze(const QString& path) {
    initFigureResources();
    const MazeLoad load = loadMazeFile(path);
    if (!load.maze) throw BadInput(load.error);
    return *load.maze;
}

QImage figure1(const Maze& maze, std::uint64_t seed) {
    const FirstGoalEntry entry = firstGoalEntry(maze, figure1Config(seed), 1);
    qCInfo(lcFigure) << "figure 1: the robot entered the goal after" << entry.ticks << "steps";
    // The panels are drawn by renderPolicyPanel, which the tests check pixel by pixel.
    const QSize panel(440, 440);
    return sideBySide({{QStringLiteral("before the transformation (to the goal)"),
                        renderPolicyPanel(maze, entry.goalDirected, panel)},
                       {QStringLiteral("after it (to home)"),
                        renderPolicyPanel(maze, entry.agent.policy(), panel)}});
}

ExperimentConfig figure4Config(ExperimentMode mode, bool paperLiteral, int runs,
                               std::uint64_t seed) {
    ExperimentConfig c;
    c.mode = mode;
    c.robots = mode == ExperimentMode::Cooperative ? 2 : 1;
    c.trials = 5;
    c.runs = runs;
    c.seed = seed;
    if (paperLiteral) {
        // The paper as written (--rules paper): its legs can wander for long, so they are capped
        // at kFigure4PaperMaxSteps (a capped leg counts that many steps and ends the robot's run).
        applyRulesPreset(RulesPreset::Paper, c);
        c.maxSteps = kFigure4PaperMaxSteps;
    }
    return c;
}

std::vector<QPointF> curve(const TrialStatistics& stats, int robot, int trials, bool deadlocks) {
    std::vector<QPointF> points;
    for (int t = 1; t <= trials; ++t) {
        const TrialSummary s = stats.summary(robot, t);
        if (s.runs) points.emplace_back(t, deadlocks ? s.meanDeadlocks : s.meanSteps);
    }
    return points;
}

QImage figure4(const Maze& maze, int runs, std::uint64_t seed) {
    std::vector<PlotSpec> plots;
    for (const bool literal : {true, false}) {
        const ExperimentConfig single =
            figure4Config(ExperimentMode::Symmetric, literal, runs, seed);
        const ExperimentConfig team =
            figure4Config(ExperimentMode::Cooperative, literal, runs, seed);
        const TrialStatistics s = runTrials(maze, single);
        const TrialStatistics c = runTrials(maze, team);
        const QString setting =
            literal ? QStringLiteral("paper (literal), --rules paper, legs capped at %1")
                          .arg(kFigure4PaperMaxSteps)
                    : QStringLiteral("project rules (defaults)");
        const QString runsText = QStringLiteral(", mean of %1 runs").arg(runs);
        PlotSpec steps{QStringLiteral("Steps per trial: ") + setting,
                       QStringLiteral("trial"),
                       QStringLiteral("steps per trial") + runsText,
                       {},
                       false,
                       false,
                       std::nullopt};
        steps.series.push_back({QStringLiteral("symmetric, 1 robot"), curve(s, 1, 5, false),
                                seriesColour(0), Qt::SolidLine});
        steps.series.push_back({QStringLiteral("cooperative, robot 1 (blue)"),
                                curve(c, 1, 5, false), seriesColour(2), Qt::SolidLine});
        steps.series.push_back({QStringLiteral("cooperative, robot 2 (red)"), curve(c, 2, 5, false),
                                seriesColour(1), Qt::DashLine});
        PlotSpec dead{QStringLiteral("Deadlocks per trial: ") + setting,
                      QStringLiteral("trial"),
                      QStringLiteral("deadlocks per trial") + runsText,
                      {},
                      false,
                      false,
                      std::nullopt};
        dead.series.push_back({QStringLiteral("cooperative, robot 1 (blue)"), curve(c, 1, 5, true),
                               seriesColour(2), Qt::SolidLine});
        dead.series.push_back({QStringLiteral("cooperative, robot 2 (red)"), curve(c, 2, 5, true),
                               seriesColour(1), Qt::DashLine});
        plots.push_back(std::move(steps));
        plots.push_back(std::move(dead));
    }
    return renderPlots(plots, 2, QSize(640, 440));
}

QImage figure5(const Maze& maze, std::uint64_t seed) {
    std::vector<std::pair<QString, QImage>> panels;
    for (const ExperimentMode mode : {ExperimentMode::Symmetric, ExperimentMode::Cooperative}) {
        ExperimentConfig config;
        config.mode = mode;
        config.robots = mode == ExperimentMode::Cooperative ? 2 : 1;
        config.trials = 1;
        config.seed = seed;
        const FirstGoalEntry entry = firstGoalEntry(maze, config, 1);
        // The goal-directed policy the robot arrived with (the transformation turns it homewards).
        const TeamSnapshot team = snapshotOf(maze, entry.agent.home(), entry.agent.position(),
                                             entry.goalDirected, &entry.agent.model());
        const QString title =
            mode == ExperimentMode::Cooperative
                ? QStringLiteral("cooperative symmetric (2 robots): step %1").arg(entry.ticks)
                : QStringLiteral("symmetric (1 robot): step %1").arg(entry.ticks);
        panels.emplace_back(title,
                            paintScene(maze, team, kWorldModelLayers, QSize(520, 420), nullptr));
    }
    return sideBySide(panels);
}

} // namespace

std::unique_ptr<QCoreApplication> makeFigureApplication(int& argc, char** argv) {
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
    return std::make_unique<QApplication>(argc, argv);
}

std::vector<char> transformDeadEnds(const DynaAgent& agent) {
    const WorldModel& model = agent.model();
    if (!agent.parameters().keepDeadEnds || !model.goal()) return {};
    return knownDeadEnds(model, model.home(), *model.goal());
}

ExperimentConfig figure1Config(std::uint64_t seed) {
    ExperimentConfig c;
    c.mode = ExperimentMode::Symmetric;
    c.robots = 1;
    c.trials = 1;
    c.seed = seed;
    return c;
}

FirstGoalEntry firstGoalEntry(const Maze& maze, const ExperimentConfig& config, int robot) {
    GridExecutor executor(maze, config, 1);
    std::optional<FirstGoalEntry> entry;
    executor.onLegEnded = [&](const LegRecord& leg) {
        if (entry || leg.robot != robot || leg.leg != Leg::Forward) return;
        if (leg.capped)
            throw std::runtime_error("robot " + std::to_string(robot) + " never reached the goal");
        const DynaAgent& agent = executor.robots()[static_cast<std::size_t>(robot - 1)].agent;
        PolicyTable goalDirected = agent.policy();
        // Section 2.2: entering the goal transformed the table; the transformation is its own
        // inverse for a fixed map, so applying it again gives the table just before it.
        std::vector<char> deadEnds = transformDeadEnds(agent);
        if (agent.symmetric()) transformPolicy(goalDirected, agent.model(), deadEnds);
        entry =
            FirstGoalEntry{agent, std::move(goalDirected), std::move(deadEnds), executor.ticks()};
    };
    while (!entry && !executor.finished())
        executor.tick();
    if (!entry)
        throw std::runtime_error("robot " + std::to_string(robot) + " never reached the goal");
    return std::move(*entry);
}

TrialStatistics runTrials(const Maze& maze, const ExperimentConfig& config) {
    TrialStatistics stats;
    for (int run = 1; run <= config.runs; ++run) {
        GridExecutor executor(maze, config, run);
        executor.onLegEnded = [&](const LegRecord& leg) { stats.add(leg); };
        executor.runToEnd();
    }
    return stats;
}

QImage renderPolicyPanel(const Maze& maze, const PolicyTable& policy, QSize size,
                         QTransform* mapping) {
    const std::vector<Cell> homes = robotHomes(maze, 1);
    const Cell home = homes.empty() ? Cell{0, 0} : homes.front();
    return paintScene(maze, snapshotOf(maze, home, home, policy, nullptr), kPolicyLayers, size,
                      mapping);
}

int runFigureCommand(const QStringList& args) {
    QCommandLineParser p;
    p.setApplicationDescription(
        "Renders the paper's figures as PNG: 1 (policy map before and after the transformation), "
        "4 (steps and deadlocks per trial, symmetric against cooperative symmetric), 5 (robot 1's "
        "world "
        "model and policy when it first enters the goal); `study` renders the study's charts from "
        "a "
        "sweep CSV (docs/study.md); `blocking` and `shortcut` are Sutton & Barto's Figures 8.4 and "
        "8.5 "
        "(cumulative reward in a maze that changes; docs/study.md, \"Worlds that change\").");
    p.addHelpOption();
    p.addPositionalArgument(
        "figure", "1, 4, 5, blocking, shortcut, study, ablation, deadlock-rules or curves");
    p.addOptions({
        {"out", "The PNG to write (default figure-N.png).", "FILE"},
        {"maze", "The maze (default: the figure's own, built in).", "FILE"},
        {"runs", "Figure 4, blocking, shortcut: runs to average over (default 30).", "R", "30"},
        {"seed", "Seed (default 1).", "S", "1"},
        {"csv", "study, ablation, deadlock-rules: the sweep CSV to read (repeatable).", "FILE"},
        {"out-dir", "study: the folder for the PNGs (default .).", "DIR", "."},
        {"prefix", "study: file name prefix (default study-).", "TEXT", "study-"},
        {"label", "curves: the legend of each --csv, in order (default: the file name).", "TEXT"},
        {"shortest", "curves: the shortest path, drawn dashed (and the table's multiples).",
         "STEPS"},
        {"title", "curves: the chart's title.", "TEXT"},
        {"q-model",
         "blocking, shortcut: the Q planners' model, tried (the book's: only the state-actions "
         "tried; the default) or map (the project's: any known state and action through the map).",
         "MODEL", "tried"},
        {"reference",
         "blocking, shortcut: draw the book reference's curves from DIR "
         "(studies/book-dyna-reference.py --curves DIR), dashed.",
         "DIR"},
    });
    if (!p.parse(args)) throw BadInput(p.errorText().toStdString()); // takes the positional figure
    if (p.isSet("help")) {
        printHelp(p, "figure");
        return kExitOk;
    }
    if (!qobject_cast<QApplication*>(QCoreApplication::instance()))
        throw std::logic_error("the figure command needs a QApplication (makeFigureApplication)");
    const QStringList positional = p.positionalArguments();
    if (positional.size() != 1)
        throw BadInput("give one figure: 1, 4, 5, blocking, shortcut, study, ablation, "
                       "deadlock-rules or curves");
    const QString which = positional.front();
    const std::uint64_t seed = unsignedOption(p, "seed");
    if (which == "ablation") {
        if (!p.isSet("csv")) throw BadInput("ablation: --csv FILE is required");
        const std::vector<AblationCell> cells = readAblation(p.values("csv"));
        const QString out = p.isSet("out") ? p.value("out") : QStringLiteral("ablation.png");
        renderAblationFigure(cells, out);
        std::printf("%s\nwrote %s\n", ablationTable(cells).c_str(), qPrintable(out));
        return kExitOk;
    }
    if (which == "deadlock-rules") {
        if (!p.isSet("csv")) throw BadInput("deadlock-rules: --csv FILE is required");
        const std::vector<AblationCell> cells = readAblation(p.values("csv"));
        const QString out = p.isSet("out") ? p.value("out") : QStringLiteral("deadlock-rules.png");
        // Each rule against the paper's.
        const std::string& paperRule = presetDeadlockRule(true);
        renderDeadlockRulesFigure(cells, paperRule, out);
        std::printf("%s\nwrote %s\n", deadlockRulesTable(cells, paperRule).c_str(),
                    qPrintable(out));
        return kExitOk;
    }
    if (which == "curves") {
        if (!p.isSet("csv")) throw BadInput("curves: --csv FILE is required");
        const QStringList files = p.values("csv"), labels = p.values("label");
        if (!labels.isEmpty() && labels.size() != files.size())
            throw BadInput("curves: give one --label per --csv (or none)");
        std::vector<Curve> curves;
        for (int i = 0; i < files.size(); ++i)
            curves.push_back(readCurve(files[i], labels.isEmpty() ? files[i] : labels[i]));
        std::optional<double> shortest;
        if (p.isSet("shortest")) shortest = doubleOption(p, "shortest");
        const QString out = p.isSet("out") ? p.value("out") : QStringLiteral("curves.png");
        renderCurvesFigure(curves, shortest,
                           p.isSet("title") ? p.value("title") : QStringLiteral("Steps per trial"),
                           out);
        std::printf("%s\nwrote %s\n", curvesTable(curves, shortest).c_str(), qPrintable(out));
        return kExitOk;
    }
    if (which == "blocking" || which == "shortcut") {
        const BookExperiment e = bookExperiment(which);
        const int runs = static_cast<int>(integerOption(p, "runs", 1, 100000));
        const QString qModel = p.value("q-model");
        if (qModel != "map" && qModel != "tried")
            throw BadInput("--q-model: '" + qModel.toStdString() + "' is not map or tried");
        const QString out =
            p.isSet("out") ? p.value("out") : QStringLiteral("figure-%1.png").arg(which);
        std::printf("%s",
                    renderBookFigure(e, runs, seed, qModel.toStdString(), p.value("reference"), out)
                        .c_str());
        std::printf("wrote %s\n", qPrintable(out));
        return kExitOk;
    }
    if (which == "study") {
        if (!p.isSet("csv")) throw BadInput("study: --csv FILE is required");
        const QStringList written =
            renderStudyFigures(p.values("csv"), p.value("out-dir"), p.value("prefix"));
        for (const QString& f : written)
            std::printf("wrote %s\n", qPrintable(f));
        return kExitOk;
    }
    QString defaultMaze;
    if (which == "1")
        defaultMaze = QStringLiteral(":/coopdyna/mazes/figure1-4x4.maze");
    else if (which == "4" || which == "5")
        defaultMaze = QStringLiteral(":/coopdyna/mazes/paper-two-robots.maze");
    else
        throw BadInput("'" + which.toStdString() +
                       "' is not a figure: give 1, 4, 5, blocking, shortcut, study, ablation, "
                       "deadlock-rules or curves");
    const int runs = static_cast<int>(integerOption(p, "runs", 1, 100000));
    const Maze maze = loadMaze(p.isSet("maze") ? p.value("maze") : defaultMaze);
    if (robotHomes(maze, which == "1" ? 1 : 2).empty())
        throw BadInput("the maze has no room for the figure's robots");
    const QString out =
        p.isSet("out") ? p.value("out") : QStringLiteral("figure-%1.png").arg(which);
    QImage image;
    if (which == "1")
        image = figure1(maze, seed);
    else if (which == "4")
        image = figure4(maze, runs, seed);
    else
        image = figure5(maze, seed);
    savePng(image, out);
    std::printf("wrote %s (%dx%d)\n", qPrintable(out), image.width(), image.height());
    return kExitOk;
}

} // namespace coopdyna::cli
