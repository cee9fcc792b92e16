// coopdyna: the operator GUI. Parses the command line, opens the maze and the main window.
#include "ArenaView.h"
#include "GuiOptions.h"
#include "MainWindow.h"
#include "ReplayWindow.h"
#include "files/MazeFile.h"

#include <QApplication>
#include <QPixmap>
#include <QScreen>
#include <QTimer>
#include <cstdio>

int main(int argc, char** argv) {
    // The command line and the maze are checked before the window system is touched, so that bad
    // input gets its message and exit code 2 even without a display.
    QStringList arguments;
    for (int i = 0; i < argc; ++i)
        arguments << QString::fromLocal8Bit(argv[i]);
    const coopdyna::GuiOptionsParse parse =
        coopdyna::parseGuiOptions(arguments, QStringLiteral(COOPDYNA_VERSION));
    if (!parse.output.isEmpty()) {
        std::fputs(qPrintable(parse.output), stdout);
        return 0;
    }
    if (!parse.options) {
        std::fprintf(stderr, "coopdyna: %s\n", qPrintable(parse.error));
        return 2;
    }
    const coopdyna::GuiOptions& options = *parse.options;
    const QString mazePath = options.maze.isEmpty()
                                 ? QStringLiteral(":/coopdyna/mazes/paper-two-robots.maze")
                                 : options.maze;
    const coopdyna::MazeLoad load = coopdyna::loadMazeFile(mazePath);
    if (!load.maze) {
        std::fprintf(stderr, "coopdyna: %s\n", load.error.c_str());
        return 2;
    }

    QApplication app(argc, argv);
    QApplication::setOrganizationName(QStringLiteral("coopdyna"));
    QApplication::setApplicationName(QStringLiteral("coopdyna"));
    QApplication::setApplicationDisplayName(QStringLiteral("coopdyna"));
    QApplication::setApplicationVersion(QStringLiteral(COOPDYNA_VERSION));
    QApplication::setDesktopFileName(QStringLiteral("coopdyna"));

    if (!options.replay.isEmpty()) { // playback only (docs/recording.md)
        QString error;
        const std::unique_ptr<coopdyna::ReplayWindow> replay =
            coopdyna::ReplayWindow::open(options.replay, error, nullptr, options.replayRun);
        if (!replay) {
            std::fprintf(stderr, "coopdyna: %s\n", qPrintable(error));
            return 2;
        }
        replay->show();
        if (!options.screenshot.isEmpty()) // a PNG of the window, then quit (as below)
            QTimer::singleShot(options.screenshotAfterMs, replay.get(), [&replay, &options] {
                if (!replay->grab().save(options.screenshot, "PNG"))
                    std::fprintf(stderr, "coopdyna: %s: cannot write the screenshot\n",
                                 qPrintable(options.screenshot));
                QCoreApplication::quit();
            });
        return app.exec();
    }
    coopdyna::MainWindow window(options, *load.maze, options.maze);
    window.show();
    if (options.autostart && options.resume.isEmpty()) // a resumed run continues by itself
        QTimer::singleShot(0, &window, &coopdyna::MainWindow::startOrResume);
    if (options.quitWhenFinished) // the window's end writes what the recorder still holds
        QObject::connect(&window.session(), &coopdyna::RunSession::stateChanged, &window,
                         [&window](coopdyna::EngineState s) {
                             if (s != coopdyna::EngineState::Finished) return;
                             QTimer::singleShot(0, &window, [&window] {
                                 window.close();
                                 QApplication::exit(0);
                             });
                         });
    if (!options.screenshot.isEmpty()) {
        QTimer::singleShot(options.screenshotAfterMs, &window, [&window, &options] {
            // On a real window system (X11, also under xvfb) the picture is what the display shows;
            // elsewhere (offscreen) the widgets render themselves.
            QPixmap shot;
            if (QGuiApplication::platformName() == QLatin1String("xcb") && window.screen())
                shot = window.screen()->grabWindow(window.winId());
            if (shot.isNull()) shot = window.grab();
            const bool saved = shot.save(options.screenshot, "PNG");
            if (!saved)
                std::fprintf(stderr, "coopdyna: %s: cannot write the screenshot\n",
                             qPrintable(options.screenshot));
            // Where the camera view is in the picture, for checks of it (CI, tests/widgets).
            const QWidget* camera = window.arenaView();
            const QPoint at = camera->mapTo(&window, QPoint(0, 0));
            const qreal dpr = shot.devicePixelRatio();
            std::printf("coopdyna: screenshot %s %dx%d, camera view %d,%d %dx%d\n",
                        qPrintable(options.screenshot), shot.width(), shot.height(),
                        qRound(at.x() * dpr), qRound(at.y() * dpr), qRound(camera->width() * dpr),
                        qRound(camera->height() * dpr));
            std::fflush(stdout);
            window.close();
            QApplication::exit(saved ? 0 : 1);
        });
    }
    return QApplication::exec();
}
