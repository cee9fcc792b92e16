// The operator GUI's command line: parsed and checked before any window opens.
#pragma once

#include <QString>
#include <QStringList>
#include <optional>

namespace coopdyna {

struct GuiOptions {
    QString maze; // empty: the paper's two-robot setup (built in)
    QString rig = QStringLiteral("sim");
    QString camera;
    QString serial;
    QString calibration;
    QString robotsConfig;
    QString recordDir; // the session folder; empty: a new one under the app's data location
    QString resume;    // a session folder to resume from its checkpoint (then also recordDir)
    QString replay;    // a session folder to play back (the replay window only)
    std::optional<int> replayRun; // --run N: which of its runs (default the last)
    bool autostart = false;
    bool quitWhenFinished = false; // quit once the run has finished (scripts, kill tests)
    QString screenshot;            // save a PNG of the window after `screenshotAfterMs` and quit
    int screenshotAfterMs = 3000;
    std::optional<double> speed;     // ticks per second; 0: as fast as possible
    std::optional<double> timeScale; // simulated rig: rig seconds per wall second
    bool grid = false;               // start with the grid executor chosen instead of the rig
    bool planningAuto = false;       // the rig's `--planning auto` (RigTrialSupervisor)
    bool calibrate = false;          // open in click-to-calibrate mode
    int calibrateDemoClicks = 0;     // sim: corners clicked for the operator (screenshots)
};

struct GuiOptionsParse {
    std::optional<GuiOptions> options;
    QString error;  // for exit code 2
    QString output; // --help / --version text, for exit code 0
};

// `arguments` includes the program name, as QCoreApplication::arguments().
GuiOptionsParse parseGuiOptions(const QStringList& arguments, const QString& version = QString());

} // namespace coopdyna
