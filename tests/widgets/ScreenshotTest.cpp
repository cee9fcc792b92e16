// `coopdyna --autostart --screenshot FILE` writes a PNG of the main window whose camera view is not
// blank: offscreen, and on a real X server (xvfb) as CI runs it.
#include <QHash>
#include <QImage>
#include <QProcess>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>

namespace {

struct Shot {
    QImage image;
    QRect camera; // the camera view's place in the image, as the app reports it
    QString error;
};

// Runs the app with `platform` (through `xvfb-run` when given) and reads its screenshot.
Shot takeScreenshot(const QString& platform, const QString& xvfbRun, QTemporaryDir& tmp) {
    const QString png = tmp.filePath(QStringLiteral("shot.png"));
    QProcess app;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("HOME"), tmp.path()); // keep the user's settings and data apart
    env.insert(QStringLiteral("XDG_DATA_HOME"), tmp.filePath(QStringLiteral("data")));
    env.insert(QStringLiteral("XDG_CONFIG_HOME"), tmp.filePath(QStringLiteral("config")));
    env.insert(QStringLiteral("QT_QPA_PLATFORM"), platform);
    app.setProcessEnvironment(env);
    QStringList args{"--autostart",
                     "--speed",
                     "50",
                     "--record-dir",
                     tmp.filePath(QStringLiteral("session")),
                     "--screenshot",
                     png,
                     "--screenshot-after",
                     "1500"};
    if (xvfbRun.isEmpty()) {
        app.start(QStringLiteral(COOPDYNA_GUI_BINARY), args);
    } else {
        args.prepend(QStringLiteral(COOPDYNA_GUI_BINARY));
        args = QStringList{"-a", "-s", "-screen 0 1600x1000x24"} + args;
        app.start(xvfbRun, args);
    }
    Shot shot;
    if (!app.waitForFinished(60000) || app.exitStatus() != QProcess::NormalExit ||
        app.exitCode() != 0) {
        shot.error =
            QStringLiteral("the app failed: ") + QString::fromUtf8(app.readAllStandardError());
        return shot;
    }
    const QString out = QString::fromUtf8(app.readAllStandardOutput());
    const QRegularExpression line(
        QStringLiteral(R"(screenshot \S+ (\d+)x(\d+), camera view (\d+),(\d+) (\d+)x(\d+))"));
    const auto m = line.match(out);
    if (!m.hasMatch()) {
        shot.error = QStringLiteral("no camera view line in: ") + out;
        return shot;
    }
    shot.camera = QRect(m.captured(3).toInt(), m.captured(4).toInt(), m.captured(5).toInt(),
                        m.captured(6).toInt());
    shot.image = QImage(png);
    if (shot.image.size() != QSize(m.captured(1).toInt(), m.captured(2).toInt()))
        shot.error = QStringLiteral("the PNG's size is not the reported one");
    return shot;
}

// Not blank: the camera view holds the arena (floor, cells, robots) in many colours, no one of
// which covers most of it.
void checkCameraArea(const Shot& shot) {
    QVERIFY2(shot.error.isEmpty(), qPrintable(shot.error));
    QVERIFY(!shot.image.isNull());
    QVERIFY(shot.image.width() >= 800 && shot.image.height() >= 600);
    QVERIFY2(shot.image.rect().contains(shot.camera), "the camera view is outside the picture");
    QVERIFY(shot.camera.width() >= shot.image.width() / 3 &&
            shot.camera.height() >= shot.image.height() / 3);
    QHash<QRgb, int> colours;
    int samples = 0;
    for (int y = shot.camera.top(); y < shot.camera.bottom(); y += 3)
        for (int x = shot.camera.left(); x < shot.camera.right(); x += 3, ++samples)
            ++colours[shot.image.pixel(x, y)];
    int largest = 0;
    for (const int n : colours)
        largest = std::max(largest, n);
    QVERIFY2(colours.size() > 50, qPrintable(QStringLiteral("%1 colours").arg(colours.size())));
    QVERIFY2(
        largest < samples * 6 / 10,
        qPrintable(QStringLiteral("one colour covers %1 of %2 samples").arg(largest).arg(samples)));
}

} // namespace

class ScreenshotTest : public QObject {
    Q_OBJECT

private slots:
    void screenshotShowsARunningArena() {
        QTemporaryDir tmp;
        checkCameraArea(takeScreenshot(QStringLiteral("offscreen"), {}, tmp));
        // The run was going: its session folder has the run's files.
        QVERIFY(QFile::exists(tmp.filePath(QStringLiteral("session/run-1-parameters.json"))));
    }

    void screenshotUnderXvfbShowsTheCameraArea() {
        // CI installs xvfb (scripts/setup-debian.sh); the README's pictures are taken this way.
        const QString xvfbRun = QStandardPaths::findExecutable(QStringLiteral("xvfb-run"));
        if (xvfbRun.isEmpty()) QSKIP("xvfb-run is not installed");
        QTemporaryDir tmp;
        checkCameraArea(takeScreenshot(QStringLiteral("xcb"), xvfbRun, tmp));
    }
};

QTEST_GUILESS_MAIN(ScreenshotTest)
#include "ScreenshotTest.moc"
