// coopdyna-cli: the headless front end (experiments and, as they land, the rig's tools).
#include "cli/BenchCommand.h"
#include "cli/CalibrateCameraCommand.h"
#include "cli/CalibrateCommand.h"
#include "cli/CliSupport.h"
#include "cli/ExperimentCommand.h"
#include "cli/RunCommand.h"
#ifdef COOPDYNA_WITH_FIGURES
#include "cli/FigureCommand.h"
#endif
#include "cli/MazeCommand.h"
#include "cli/SweepCommand.h"
#include "cli/TrackCommand.h"

#include <QCoreApplication>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <string_view>

namespace {

using Command = std::function<int(const QStringList&)>;

const std::map<QString, std::pair<Command, const char*>>& commands() {
    static const std::map<QString, std::pair<Command, const char*>> table{
        {"experiment",
         {coopdyna::cli::runExperimentCommand, "run Dyna-PI experiments in the grid world"}},
        {"run",
         {coopdyna::cli::runRigCommand,
          "run trials on the closed-loop rig (simulated or hardware)"}},
        {"bench", {coopdyna::cli::runBenchCommand, "measure the rig's parts (bench radio)"}},
        {"maze",
         {coopdyna::cli::runMazeCommand,
          "maze generate: write a seeded maze; maze import: read a MovingAI .map"}},
        {"sweep",
         {coopdyna::cli::runSweepCommand,
          "run a parameter sweep on all cores into one CSV (or shards: merge, slurm)"}},
        {"calibrate",
         {coopdyna::cli::runCalibrateCommand,
          "fit the image -> ground homography from point pairs"}},
        {"calibrate-camera",
         {coopdyna::cli::runCalibrateCameraCommand,
          "fit the lens intrinsics (camera matrix, distortion) to chessboard photos"}},
        {"track", {coopdyna::cli::runTrackCommand, "track the robots' colour markers in a video"}},
#ifdef COOPDYNA_WITH_FIGURES
        {"figure",
         {coopdyna::cli::runFigureCommand,
          "render the paper's figures 1, 4, 5 (or the study's) as PNG"}},
#endif
    };
    return table;
}

void usage(std::FILE* to) {
    std::fputs(
        "usage: coopdyna-cli COMMAND [OPTIONS]   (coopdyna-cli COMMAND --help for its options)\n"
        "commands:\n",
        to);
    for (const auto& [name, entry] : commands())
        std::fprintf(to, "  %-12s %s\n", qPrintable(name), entry.second);
}

} // namespace

int main(int argc, char** argv) {
    // Only `figure` paints (Qt Charts needs a QApplication); every other command stays headless.
    std::unique_ptr<QCoreApplication> app;
#ifdef COOPDYNA_WITH_FIGURES
    if (argc >= 2 && std::string_view(argv[1]) == "figure")
        app = coopdyna::cli::makeFigureApplication(argc, argv);
#endif
    if (!app) app = std::make_unique<QCoreApplication>(argc, argv);
    QCoreApplication::setApplicationName("coopdyna-cli");
    QCoreApplication::setApplicationVersion(COOPDYNA_VERSION);
    QStringList args = QCoreApplication::arguments();
    if (args.size() < 2 || args[1] == "--help" || args[1] == "-h") {
        usage(args.size() < 2 ? stderr : stdout);
        return args.size() < 2 ? coopdyna::cli::kExitBadInput : coopdyna::cli::kExitOk;
    }
    const QString name = args[1];
    const auto it = commands().find(name);
    if (it == commands().end()) {
        std::fprintf(stderr, "coopdyna-cli: unknown command '%s'\n", qPrintable(name));
        usage(stderr);
        return coopdyna::cli::kExitBadInput;
    }
    args.removeAt(0); // the subcommand's parser sees its own name first
    try {
        return it->second.first(args);
    } catch (const coopdyna::cli::BadInput& e) {
        std::fprintf(stderr, "coopdyna-cli %s: %s\n", qPrintable(name), e.what());
        return coopdyna::cli::kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "coopdyna-cli %s: error: %s\n", qPrintable(name), e.what());
        return coopdyna::cli::kExitFailure;
    }
}
