// The command list of coopdyna-cli (name, summary, program) and the hand-over to that program.
#include "cli/CliDispatch.h"

#include "cli/CliSupport.h"

#include <QCoreApplication>
#include <QFile>
#include <QFileInfo>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string_view>
#include <unistd.h>
#include <vector>

namespace coopdyna::cli {
namespace {

struct CommandInfo {
    const char* name;
    const char* summary;
    const char* program; // the k...Program that runs it
};

// Every command, in the order --help lists them. A new command is a line here and an entry in
// the `here` list of the program that runs it (main.cpp, DevicesMain.cpp or FigureMain.cpp).
constexpr CommandInfo kCommands[] = {
    {"bench", "measure the rig's parts (bench radio)", kDevicesProgram},
    {"calibrate", "fit the image -> ground homography from point pairs", kDevicesProgram},
    {"calibrate-camera", "fit the lens intrinsics (camera matrix, distortion) to chessboard photos",
     kDevicesProgram},
    {"experiment", "run Dyna-PI experiments in the grid world", kCliProgram},
#ifdef COOPDYNA_WITH_FIGURES
    {"figure", "render the paper's figures 1, 4, 5 (or the study's) as PNG", kFigureProgram},
#endif
    {"maze", "maze generate: write a seeded maze; maze import: read a MovingAI .map", kCliProgram},
#ifdef COOPDYNA_WITH_FIGURES
    {"replay", "play back a recorded session: verify it, the team at any moment, a video",
     kFigureProgram},
#endif
    {"run", "run trials on the closed-loop rig (simulated or hardware)", kDevicesProgram},
    {"sweep", "run a parameter sweep on all cores into one CSV (or shards: merge, slurm)",
     kCliProgram},
    {"track", "track the robots' colour markers in a video", kDevicesProgram},
};

void usage(std::FILE* to) {
    std::fputs(
        "usage: coopdyna-cli COMMAND [OPTIONS]   (coopdyna-cli COMMAND --help for its options)\n"
        "commands:\n",
        to);
    for (const CommandInfo& c : kCommands)
        std::fprintf(to, "  %-12s %s\n", c.name, c.summary);
}

int runHere(const LocalCommand& command, QStringList args) {
    args.removeAt(0); // the command's parser sees its own name first
    try {
        return command.run(args);
    } catch (const BadInput& e) {
        std::fprintf(stderr, "coopdyna-cli %s: %s\n", command.name, e.what());
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "coopdyna-cli %s: error: %s\n", command.name, e.what());
        return kExitFailure;
    }
}

// Replaces this process by `program` (beside this one) with the same arguments; returns only
// when that fails, with the exit code.
int runBeside(const CommandInfo& command, int argc, char** argv) {
    const QString path = QCoreApplication::applicationDirPath() + '/' + command.program;
    const QByteArray file = QFile::encodeName(path);
    if (!QFileInfo(path).isExecutable()) {
        std::fprintf(stderr,
                     "coopdyna-cli %s: %s is missing: this command runs in %s, which is built "
                     "and installed beside coopdyna-cli\n",
                     command.name, file.constData(), command.program);
        return kExitFailure;
    }
    std::vector<char*> arguments(argv, argv + argc);
    arguments[0] = const_cast<char*>(file.constData());
    arguments.push_back(nullptr);
    std::fflush(stdout);
    std::fflush(stderr);
    ::execv(file.constData(), arguments.data());
    std::fprintf(stderr, "coopdyna-cli %s: cannot start %s: %s\n", command.name, file.constData(),
                 std::strerror(errno));
    return kExitFailure;
}

} // namespace

int dispatch(const char* program, std::span<const LocalCommand> here, int argc, char** argv) {
    const QStringList args = QCoreApplication::arguments();
    if (args.size() < 2 || args[1] == "--help" || args[1] == "-h") {
        usage(args.size() < 2 ? stderr : stdout);
        return args.size() < 2 ? kExitBadInput : kExitOk;
    }
    const QString name = args[1];
    const auto local = std::find_if(here.begin(), here.end(),
                                    [&](const LocalCommand& c) { return name == c.name; });
    if (local != here.end()) return runHere(*local, args);
    const auto listed = std::find_if(std::begin(kCommands), std::end(kCommands),
                                     [&](const CommandInfo& c) { return name == c.name; });
    if (listed == std::end(kCommands)) {
        std::fprintf(stderr, "coopdyna-cli: unknown command '%s'\n", qPrintable(name));
        usage(stderr);
        return kExitBadInput;
    }
    if (std::string_view(listed->program) == program) { // listed here but not linked: a bug
        std::fprintf(stderr, "coopdyna-cli %s: %s does not hold this command\n", listed->name,
                     program);
        return kExitFailure;
    }
    return runBeside(*listed, argc, argv);
}

} // namespace coopdyna::cli
