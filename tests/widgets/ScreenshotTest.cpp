// `coopdyna --autostart --screenshot FILE` writes a PNG of the main window whose arena is not blank.
#include <QImage>
#include <QProcess>
#include <QSet>
#include <QTemporaryDir>
#include <QTest>

class ScreenshotTest : public QObject {
    Q_OBJECT

private slots:
    void screenshotShowsARunningArena() {
        QTemporaryDir tmp;
        const QString png = tmp.filePath(QStringLiteral("shot.png"));
        QProcess app;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("HOME"), tmp.path()); // keep the user's settings and data apart
        env.insert(QStringLiteral("XDG_DATA_HOME"), tmp.filePath(QStringLiteral("data")));
        env.insert(QStringLiteral("XDG_CONFIG_HOME"), tmp.filePath(QStringLiteral("config")));
        app.setProcessEnvironment(env);
        app.start(QStringLiteral(COOPDYNA_GUI_BINARY),
                  {"--autostart", "--speed", "50", "--record-dir", tmp.filePath(QStringLiteral("session")),
                   "--screenshot", png, "--screenshot-after", "1500"});
        QVERIFY(app.waitForFinished(60000));
        QCOMPARE(app.exitStatus(), QProcess::NormalExit);
        QCOMPARE(app.exitCode(), 0);
        const QImage shot(png);
        QVERIFY(!shot.isNull());
        QVERIFY(shot.width() >= 800 && shot.height() >= 600);
        // The centre of the window is the arena: maze cells, robots and arrows, not one flat colour.
        QSet<QRgb> colours;
        const QRect centre(shot.width() / 3, shot.height() / 4, shot.width() / 3, shot.height() / 3);
        for (int y = centre.top(); y < centre.bottom(); y += 3)
            for (int x = centre.left(); x < centre.right(); x += 3) colours.insert(shot.pixel(x, y));
        QVERIFY2(colours.size() > 8, qPrintable(QString::number(colours.size())));
        // The run was going: its session folder has the run's files.
        QVERIFY(QFile::exists(tmp.filePath(QStringLiteral("session/run-1-parameters.json"))));
    }
};

QTEST_GUILESS_MAIN(ScreenshotTest)
#include "ScreenshotTest.moc"
