#include "GuiOptions.h"

#include <QCommandLineParser>
#include <QFileInfo>
#include <QUrl>

namespace coopdyna {

namespace {

QString checkReadableFile(const QString& option, const QString& path) {
    const QFileInfo info(path);
    if (!info.exists()) return QStringLiteral("--%1 %2: no such file").arg(option, path);
    if (!info.isFile() || !info.isReadable())
        return QStringLiteral("--%1 %2: not a readable file").arg(option, path);
    return {};
}

} // namespace

GuiOptionsParse parseGuiOptions(const QStringList& arguments, const QString& versionText) {
    QCommandLineParser p;
    p.setApplicationDescription(QStringLiteral(
        "coopdyna: operator station for cooperative multi-robot Dyna learning.\n"
        "With no options it opens on the paper's two-robot setup on the simulated rig (simulated "
        "robots, radio and overhead camera); --grid runs trials on the fast grid executor, --rig "
        "hardware on a real camera and radio."));
    const QCommandLineOption help = p.addHelpOption();
    const QCommandLineOption version = p.addVersionOption();
    p.addOptions({
        {"maze", "Open this .maze file.", "FILE"},
        {"rig", "sim (default) or hardware.", "RIG", "sim"},
        {"camera", "Camera source: a device index, a video file or a URL (hardware rig).", "SRC"},
        {"serial", "Serial port of the robots' radio (hardware rig).", "PORT"},
        {"calibration", "Calibration JSON (image -> ground homography).", "FILE"},
        {"robots-config",
         "Robots JSON (rig/RigConfigFile.h): physics and controller, and the markers if it has a "
         "'robots' section.",
         "FILE"},
        {"record-dir", "Record the session into DIR (created if needed).", "DIR"},
        {"resume",
         "Resume the session recorded in DIR from its last checkpoint (grid executor or rig) and "
         "record on "
         "into it.",
         "SESSION"},
        {"replay",
         "Play back the session recorded in DIR (docs/recording.md): its replay window, read "
         "only.",
         "SESSION"},
        {"run", "With --replay: the run of the session to play back (default its last).", "N"},
        {"autostart", "Start a run as soon as the window is up."},
        {"quit-when-finished",
         "Quit once the run (started or resumed) has finished and its files are written "
         "(scripted runs)."},
        {"speed", "Ticks per second of the grid executor, or 'max'.", "TPS"},
        {"time-scale", "Simulated rig: rig seconds per wall second (0.1..50, default 1).", "X"},
        {"grid", "Run trials on the fast grid executor instead of the rig."},
        {"planning",
         "fixed (K hypothetical steps per real step, default) or auto (the rig only: each "
         "robot plans on the rig's planning thread until its next decision is due, at least K).",
         "MODE"},
        {"calibrate", "Open in click-to-calibrate mode once the camera shows a frame."},
        {"calibrate-demo",
         "With --calibrate on the simulated rig: click the first N (0..4) corners where "
         "the simulated camera shows them (screenshots, demos).",
         "N"},
        {"screenshot", "Save a PNG of the main window after a while, then quit.", "FILE"},
        {"screenshot-after", "Milliseconds before the screenshot (default 3000).", "MS", "3000"},
    });
    GuiOptionsParse out;
    if (!p.parse(arguments)) {
        out.error = p.errorText();
        return out;
    }
    if (p.isSet(help)) {
        out.output =
            p.helpText().replace(QStringLiteral("<executable_name>"), QStringLiteral("coopdyna"));
        return out;
    }
    if (p.isSet(version)) {
        out.output = QStringLiteral("coopdyna %1\n").arg(versionText);
        return out;
    }
    if (!p.positionalArguments().isEmpty()) {
        out.error = QStringLiteral("unexpected argument: %1").arg(p.positionalArguments().front());
        return out;
    }
    GuiOptions o;
    o.maze = p.value("maze");
    o.rig = p.value("rig");
    if (o.rig != QLatin1String("sim") && o.rig != QLatin1String("hardware")) {
        out.error = QStringLiteral("--rig %1: must be sim or hardware").arg(o.rig);
        return out;
    }
    if (p.isSet("maze"))
        if (QString e = checkReadableFile("maze", o.maze); !e.isEmpty())
            return {std::nullopt, e, {}};
    o.camera = p.value("camera");
    if (p.isSet("camera")) {
        // A device index or a URL cannot be checked before opening; a file can.
        bool isIndex = false;
        o.camera.toInt(&isIndex);
        const bool isUrl = QUrl(o.camera).scheme().size() > 1;
        if (o.camera.isEmpty()) return {std::nullopt, QStringLiteral("--camera: empty source"), {}};
        if (!isIndex && !isUrl && !o.camera.startsWith(QLatin1String("/dev/")))
            if (QString e = checkReadableFile("camera", o.camera); !e.isEmpty())
                return {std::nullopt, e, {}};
    }
    o.serial = p.value("serial");
    if (p.isSet("serial") && o.serial.isEmpty())
        return {std::nullopt, QStringLiteral("--serial: empty port name"), {}};
    o.calibration = p.value("calibration");
    if (p.isSet("calibration"))
        if (QString e = checkReadableFile("calibration", o.calibration); !e.isEmpty())
            return {std::nullopt, e, {}};
    o.robotsConfig = p.value("robots-config");
    if (p.isSet("robots-config"))
        if (QString e = checkReadableFile("robots-config", o.robotsConfig); !e.isEmpty())
            return {std::nullopt, e, {}};
    o.recordDir = p.value("record-dir");
    if (p.isSet("record-dir") && o.recordDir.isEmpty())
        return {std::nullopt, QStringLiteral("--record-dir: empty path"), {}};
    if (p.isSet("record-dir") && QFileInfo(o.recordDir).exists() && !QFileInfo(o.recordDir).isDir())
        return {
            std::nullopt, QStringLiteral("--record-dir %1: not a directory").arg(o.recordDir), {}};
    o.replay = p.value("replay");
    if (p.isSet("replay") && !QFileInfo(o.replay).isDir())
        return {
            std::nullopt,
            QStringLiteral("--replay %1: not a session folder (no such directory)").arg(o.replay),
            {}};
    if (p.isSet("run")) {
        bool okRun = false;
        const int run = p.value("run").toInt(&okRun);
        if (!okRun || run < 1)
            return {
                std::nullopt,
                QStringLiteral("--run %1: must be a run number (1, 2, ...)").arg(p.value("run")),
                {}};
        if (!p.isSet("replay"))
            return {std::nullopt,
                    QStringLiteral("--run N picks the run to play back: it needs --replay SESSION"),
                    {}};
        o.replayRun = run;
    }
    o.resume = p.value("resume");
    if (p.isSet("resume")) {
        // The folder's contents are checked when the window resumes it (the banner names the file).
        if (o.resume.isEmpty()) return {std::nullopt, QStringLiteral("--resume: empty path"), {}};
        if (!QFileInfo(o.resume).isDir())
            return {std::nullopt,
                    QStringLiteral("--resume %1: not a session folder (no such directory)")
                        .arg(o.resume),
                    {}};
        if (p.isSet("record-dir") &&
            QFileInfo(o.recordDir).absoluteFilePath() != QFileInfo(o.resume).absoluteFilePath())
            return {std::nullopt,
                    QStringLiteral("--resume SESSION records into SESSION: leave out --record-dir"),
                    {}};
        o.recordDir = o.resume;
    }
    o.autostart = p.isSet("autostart");
    o.quitWhenFinished = p.isSet("quit-when-finished");
    if (p.isSet("speed")) {
        const QString s = p.value("speed");
        bool ok = false;
        const double v = s == QLatin1String("max") ? 0.0 : s.toDouble(&ok);
        if (s != QLatin1String("max") && (!ok || !(v > 0) || v > 1e6))
            return {
                std::nullopt,
                QStringLiteral("--speed %1: must be a positive number of ticks per second or 'max'")
                    .arg(s),
                {}};
        o.speed = v;
    }
    if (p.isSet("time-scale")) {
        bool okScale = false;
        const double v = p.value("time-scale").toDouble(&okScale);
        if (!okScale || !(v >= 0.1) || v > 50)
            return {std::nullopt,
                    QStringLiteral("--time-scale %1: must be 0.1..50").arg(p.value("time-scale")),
                    {}};
        o.timeScale = v;
    }
    o.grid = p.isSet("grid");
    if (p.isSet("planning")) {
        const QString mode = p.value("planning");
        if (mode != QLatin1String("fixed") && mode != QLatin1String("auto"))
            return {
                std::nullopt, QStringLiteral("--planning %1: must be fixed or auto").arg(mode), {}};
        o.planningAuto = mode == QLatin1String("auto");
        if (o.planningAuto && o.grid)
            return {std::nullopt,
                    QStringLiteral("--planning auto: only on the rig: the grid executor's steps "
                                   "take no time to plan in (leave out --grid)"),
                    {}};
    }
    o.calibrate = p.isSet("calibrate");
    if (p.isSet("calibrate-demo")) {
        bool okN = false;
        o.calibrateDemoClicks = p.value("calibrate-demo").toInt(&okN);
        if (!okN || o.calibrateDemoClicks < 0 || o.calibrateDemoClicks > 4 || !o.calibrate ||
            o.rig != QLatin1String("sim"))
            return {std::nullopt,
                    QStringLiteral(
                        "--calibrate-demo %1: must be 0..4, with --calibrate on the simulated rig")
                        .arg(p.value("calibrate-demo")),
                    {}};
    }
    if (o.rig == QLatin1String("hardware") && (o.camera.isEmpty() || o.serial.isEmpty()))
        return {std::nullopt,
                QStringLiteral("--rig hardware needs --camera SRC and --serial PORT"),
                {}};
    o.screenshot = p.value("screenshot");
    if (p.isSet("screenshot")) {
        if (o.screenshot.isEmpty())
            return {std::nullopt, QStringLiteral("--screenshot: empty file name"), {}};
        const QFileInfo dir(QFileInfo(o.screenshot).absolutePath());
        if (!dir.isDir() || !dir.isWritable())
            return {std::nullopt,
                    QStringLiteral("--screenshot %1: cannot write in %2")
                        .arg(o.screenshot, dir.filePath()),
                    {}};
    }
    bool ok = false;
    o.screenshotAfterMs = p.value("screenshot-after").toInt(&ok);
    if (!ok || o.screenshotAfterMs < 0 || o.screenshotAfterMs > 3600000)
        return {std::nullopt,
                QStringLiteral("--screenshot-after %1: must be 0..3600000 milliseconds")
                    .arg(p.value("screenshot-after")),
                {}};
    out.options = o;
    return out;
}

} // namespace coopdyna
