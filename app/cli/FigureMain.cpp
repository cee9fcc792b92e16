// coopdyna-cli-figure: runs `coopdyna-cli figure` (the widgets and Qt Charts, painted offscreen).
#include "cli/CliDispatch.h"
#include "cli/FigureCommand.h"
#include "cli/ReplayCommand.h"

#include <QCoreApplication>
#include <memory>

int main(int argc, char** argv) {
    // Started by coopdyna-cli in its place (same pid and arguments); Qt Charts needs a
    // QApplication, on the offscreen platform unless QT_QPA_PLATFORM says otherwise.
    const std::unique_ptr<QCoreApplication> app = coopdyna::cli::makeFigureApplication(argc, argv);
    QCoreApplication::setApplicationName("coopdyna-cli");
    QCoreApplication::setApplicationVersion(COOPDYNA_VERSION);
    static constexpr coopdyna::cli::LocalCommand here[] = {
        {"figure", coopdyna::cli::runFigureCommand},
        {"replay", coopdyna::cli::runReplayCommand},
    };
    return coopdyna::cli::dispatch(coopdyna::cli::kFigureProgram, here, argc, argv);
}
