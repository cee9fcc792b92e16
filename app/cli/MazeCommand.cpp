#include "cli/MazeCommand.h"

#include "cli/CliSupport.h"
#include "files/MazeFile.h"
#include "grid/MazeFormat.h"
#include "grid/MazeGenerator.h"

#include <cstdio>

namespace coopdyna::cli {

int runMazeCommand(const QStringList& args) {
    if (args.size() < 2 || args[1] != "generate")
        throw BadInput(
            "usage: coopdyna-cli maze generate --kind random|perfect|rooms --rows R --cols C "
            "[--density D] [--robots N] --seed S --out FILE");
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
        std::fputs(qPrintable(p.helpText()), stdout);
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
