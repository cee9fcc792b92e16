#include "cli/MazeCommand.h"

#include "cli/CliSupport.h"
#include "files/MazeFile.h"
#include "grid/MazeFormat.h"
#include "grid/MazeGenerator.h"

#include <cstdio>

namespace coopdyna::cli {

namespace {

// "R,C" (0-based row and column) or BadInput naming the option.
Cell cellOption(const QCommandLineParser& p, const QString& name) {
    const QStringList parts = p.value(name).split(',');
    bool okRow = false, okCol = false;
    const int row = parts.size() == 2 ? parts[0].trimmed().toInt(&okRow) : 0;
    const int col = parts.size() == 2 ? parts[1].trimmed().toInt(&okCol) : 0;
    if (!okRow || !okCol)
        throw BadInput("--" + name.toStdString() + ": '" + p.value(name).toStdString() +
                       "' is not ROW,COLUMN (0-based whole numbers)");
    return {row, col};
}

// `maze import FILE.map --out FILE.maze [--home R,C] [--goal R,C]`.
int runMazeImport(const QStringList& args) {
    QCommandLineParser p;
    p.setApplicationDescription(
        "Converts a MovingAI benchmark map (.map) into a .maze: @ T O W are obstacles, . G S free; "
        "only the largest 4-connected free region is kept. Default home: the free cell with the "
        "smallest row+column (ties: smaller row); default goal: the cell farthest from the home "
        "by breadth-first distance (ties: larger row, then larger column).");
    p.addHelpOption();
    p.addPositionalArgument("FILE.map", "The MovingAI map to read.");
    p.addOptions({
        {"out", "The .maze file to write.", "FILE"},
        {"home", "Home S of robot 1 (0-based row,column; default as above).", "R,C"},
        {"goal", "The goal G (0-based row,column; default as above).", "R,C"},
    });
    QStringList rest = args;
    rest.removeAt(1);                                                // "import"
    if (!p.parse(rest)) throw BadInput(p.errorText().toStdString()); // one positional argument
    if (p.isSet("help")) {
        printHelp(p, "maze import");
        return kExitOk;
    }
    if (p.positionalArguments().size() != 1)
        throw BadInput("usage: coopdyna-cli maze import FILE.map --out FILE.maze [--home R,C] "
                       "[--goal R,C]");
    if (!p.isSet("out")) throw BadInput("--out is required");
    MapEndpoints endpoints;
    if (p.isSet("home")) endpoints.home = cellOption(p, "home");
    if (p.isSet("goal")) endpoints.goal = cellOption(p, "goal");
    const QString in = p.positionalArguments().front();
    const MazeLoad load = loadMovingAiMapFile(in, endpoints);
    if (!load.maze) throw BadInput(load.error);
    const Maze& maze = *load.maze;
    if (const std::string error = saveMazeFile(maze, p.value("out")); !error.empty())
        throw std::runtime_error(error);
    int freeCells = 0;
    for (int r = 0; r < maze.rows(); ++r)
        for (int c = 0; c < maze.cols(); ++c)
            freeCells += maze.isFree({r, c}) ? 1 : 0;
    const Cell home = *maze.markedHome(1);
    std::printf("%s: %dx%d, %d free cells, home %d,%d, goal %d,%d, shortest path %d\n",
                qPrintable(p.value("out")), maze.rows(), maze.cols(), freeCells, home.row, home.col,
                maze.goal().row, maze.goal().col,
                shortestPathLength(maze, home, maze.goal()).value_or(-1));
    return kExitOk;
}

} // namespace

int runMazeCommand(const QStringList& args) {
    if (args.size() >= 2 && args[1] == "import") return runMazeImport(args);
    if (args.size() < 2 || args[1] != "generate")
        throw BadInput(
            "usage: coopdyna-cli maze generate --kind random|perfect|rooms --rows R --cols C "
            "[--density D] [--robots N] --seed S --out FILE\n"
            "       coopdyna-cli maze import FILE.map --out FILE.maze [--home R,C] [--goal R,C]");
    QCommandLineParser p;
    p.setApplicationDescription("Writes a seeded maze that satisfies the .maze format's rules.");
    p.addHelpOption();
    p.addOptions({
        {"kind", "random, perfect or rooms.", "KIND"},
        {"rows", "Rows (2..1000).", "R"},
        {"cols", "Columns (2..1000).", "C"},
        {"density", "Obstacle probability of a random maze (default 0.25).", "D", "0.25"},
        {"robots", "Robots the maze must have room for (default 1).", "N", "1"},
        {"seed", "Seed.", "S"},
        {"out", "The .maze file to write.", "FILE"},
    });
    QStringList rest = args;
    rest.removeAt(1); // "generate"
    parseOrThrow(p, rest);
    if (p.isSet("help")) {
        printHelp(p, "maze generate");
        return kExitOk;
    }
    for (const char* required : {"kind", "rows", "cols", "seed", "out"})
        if (!p.isSet(required)) throw BadInput(std::string("--") + required + " is required");
    MazeGeneratorSettings s;
    const auto kind = mazeKindFromName(p.value("kind").toStdString());
    if (!kind)
        throw BadInput("--kind: '" + p.value("kind").toStdString() +
                       "' is not random, perfect or rooms");
    s.kind = *kind;
    s.rows = static_cast<int>(integerOption(p, "rows", 2, kMaxMazeSide));
    s.cols = static_cast<int>(integerOption(p, "cols", 2, kMaxMazeSide));
    s.density = doubleOption(p, "density");
    s.robots = static_cast<int>(integerOption(p, "robots", 1, kMaxRobots));
    s.seed = unsignedOption(p, "seed");
    if (auto problem = validate(s)) throw BadInput(*problem);
    Maze maze;
    try {
        maze = generateMaze(s);
    } catch (const std::invalid_argument& e) {
        throw BadInput(e.what());
    }
    if (const std::string error = saveMazeFile(maze, p.value("out")); !error.empty())
        throw std::runtime_error(error);
    std::printf("%s: %s, shortest path %d\n", qPrintable(p.value("out")), maze.name().c_str(),
                shortestPathLength(maze, *maze.markedHome(1), maze.goal()).value_or(-1));
    return kExitOk;
}

} // namespace coopdyna::cli
