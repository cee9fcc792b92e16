// The operator's main window: arena view in the middle, docks for trial controls, world models,
// learning curves and robots; maze editing; one RunSession (app/run) over the grid executor and the
// rig, asked by its traits, never by a backend's type; settings; the session folder.
#pragma once

#include "CalibrationSession.h"
#include "GuiOptions.h"
#include "MazeDocument.h"
#include "NoticeKey.h"
#include "RunCauseText.h"
#include "RunSession.h"
#include "TeamSnapshot.h"
#include "vision/HomographyCalibration.h"

#include <QElapsedTimer>
#include <QMainWindow>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

class QAction;
class QActionGroup;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QSpinBox;

namespace coopdyna {

class ArenaView;
class LearningCurvesView;
class NoticeBanner;
class RobotsTableModel;
class StatusFields;
class EmergencyStopKey;
class TrialControlsPanel;
class WorldModelsPanel;

class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    MainWindow(const GuiOptions& options, const Maze& maze, const QString& mazePath,
               QWidget* parent = nullptr);
    ~MainWindow() override;

    // For tests and the screenshot: the parts the operator sees.
    RunSession& session() { return *session_; }
    // The calibration in use (image -> ground): the operator's, the file's, or none.
    const std::optional<Calibration>& calibration() const { return calibration_; }
    CalibrationSession* calibrationSession() const { return calibrating_.get(); }
    MazeDocument& document() { return document_; }
    ArenaView* arenaView() const { return arena_; }
    TrialControlsPanel* controls() const { return controls_; }
    NoticeBanner* banner() const { return banner_; }
    RobotsTableModel* robotsModel() const { return robotsModel_; }
    const QString& sessionDirectory() const { return sessionDirectory_; }
    StatusFields* statusFields() const { return status_; }
    EmergencyStopKey* emergencyStopKey() const { return escape_; }
    // The rig's faults that hold now (from the newest snapshot of the runner in use).
    const std::vector<RunCauseNotice>& faults() const { return faults_; }
    // Every status and banner message of the session, one per line with its time (View ▸ Messages).
    QString messagesLog() const;
    // The keys of the window (Help ▸ Keyboard shortcuts): keys, what they do.
    std::vector<std::pair<QString, QString>> shortcutList() const;
    QString aboutText() const;
    // Asks the operator before an action that would end or abandon a run (Quit, Stop, a new Start):
    // returns true to go on. The default asks with a QMessageBox (and never in --screenshot runs,
    // which have no operator); tests inject their own.
    using Confirm = std::function<bool(const QString& title, const QString& text)>;
    void setConfirm(Confirm confirm) { confirm_ = std::move(confirm); }
    // Opens a folder in the desktop's file manager (File ▸ Open the session folder): returns false
    // where there is none. The default is QDesktopServices::openUrl; tests inject their own.
    using OpenFolder = std::function<bool(const QString& folder)>;
    void setOpenFolder(OpenFolder open) { openFolder_ = std::move(open); }
    // When the operator's maze edits during a run take effect (Edit ▸ Maze edits in a run).
    MazeChangeTiming mazeChangeTiming() const { return changeTiming_; }
    void setMazeChangeTiming(MazeChangeTiming timing);
    // The last run's learned picture that a maze edit hides (kept, not lost), if any.
    const TeamSnapshotPtr& hiddenLearnedState() const { return learned_; }

public slots:
    void startOrResume();
    void emergencyStop();
    // A latched E-STOP's deliberate release (asks first): the held run goes on where it stood.
    void releaseEmergencyStop();
    // Recovery in place: the rig's agents go on from where the camera sees the robots.
    void acceptTrackedCells();
    // A latched E-STOP holds the run in the window (Release continues it, Stop ends it).
    bool emergencyStopLatched() const { return latched_; }
    // A banner line per typed key (NoticeKey.h): the engines' causes (RunCause, through
    // reportCause/clearCause too) and the window's own (WindowCause: files, refusals).
    void reportError(const coopdyna::NoticeKey& cause, const QString& message);
    void reportCause(coopdyna::RunCause cause, const QString& message);
    void clearCause(coopdyna::RunCause cause);
    // Click-to-calibrate: begin (needs a camera frame), accept the fit, or cancel.
    void beginCalibration();
    bool acceptCalibration();
    void cancelCalibration();
    void pause();
    void stop();
    // Continues the session recorded in `directory` from its last checkpoint, on the grid executor,
    // recording on into it (`--resume SESSION`, File ▸ Resume session…). A bad folder: the banner
    // names the file and nothing changes.
    void resumeSession(const QString& directory);
    // Opens a .maze file (File ▸ Open after its dialog): a bad file is named in the banner and
    // nothing changes. False if it was not opened.
    bool openMazeFile(const QString& path);

protected:
    void closeEvent(QCloseEvent* event) override;

private:
    void buildActions();
    void buildDocks();
    void buildToolBars();
    void buildStatusBar();
    void buildHelpMenu();
    QWidget* buildMessagesPane();
    void setSessionDirectory(const QString& directory);
    void openSessionFolder();
    void logMessage(const QString& message);
    void showShortcuts();
    void showAbout();
    void updateProgress(const TeamSnapshot& snapshot);
    void noteLeg(const LegRecord& leg);
    QString runSummary(EngineState end) const;
    void beginRunRecord(int run, const ExperimentConfig& config);
    void onStateChanged(EngineState state);
    void onSnapshot(TeamSnapshotPtr snapshot);
    // The banner lists every fault of the rig that holds; the state label says what and why.
    void showFaults(const std::vector<RunCauseNotice>& faults);
    void updateStateLabel();
    void updateRunnerLabel();
    // An action refused, with the reason, in the banner (a WindowCause::Refused…); refusals are
    // stale once the run's state changes and are cleared then.
    void refuse(WindowCause what, const QString& message);
    // Settings restored from an earlier session that the rig cannot run are adjusted, with a
    // notice saying what changed.
    void adjustRestoredSettings();
    int rigRobotLimit() const;
    // The camera frames the maze it is given (the simulated rig's): it has its own calibration.
    bool simulatedCamera() const;
    QString rigMarkersProblem(int robots) const;
    void onMazeChanged();
    // Issue 29: an edit of the world during a run goes to the runner in use; why one cannot be
    // taken where the team stands (the newest snapshot), or empty.
    void sendMazeChange();
    QString runChangeRefusal(const Maze& after) const;
    void onMazeChangeRefused(const QString& why, const Maze& running);
    void onMazeChangeApplied(const QString& at, const QString& text);
    // A maze that marks homes beyond S (`2`..`9`) sets the number of robots to its highest home.
    void followMazeHomes();
    void updateTitle();
    QString runSignature(const TrialSetup& setup) const;
    void updateFocusChoices(int robots);
    void applyFocus();
    void openMaze();
    bool saveMaze(bool askPath);
    bool confirmDiscard();
    // Quit, Stop or a new Start would end or abandon run N: ask (true: go on).
    enum class RunLoss { Quit, Stop, NewStart };
    bool confirmRunLoss(RunLoss what);
    bool ask(const QString& title, const QString& text, const QString& yes);
    void exportCurves(bool png);
    void restoreSettings();
    void saveSettings();
    void applySpeed();
    void prepareRig();
    void applyCalibration();
    void updateCalibrationOverlay();
    void onCalibrationClick(QPointF image);
    void saveCalibrationAs();
    void loadCalibration(const QString& path);
    PlaneHomography overlayHomography() const;

    GuiOptions options_;
    MazeDocument document_;
    std::unique_ptr<RunSession> session_;
    std::optional<Calibration> calibration_;
    GridShape calibratedShape_{0, 0}; // the maze the calibration was made for
    double calibratedCellSide_ = 0;
    std::unique_ptr<CalibrationSession> calibrating_;
    QWidget* calibrationBar_ = nullptr;
    QLabel* calibrationInfo_ = nullptr;
    QImage lastFrame_;
    QString sessionDirectory_;
    EngineState state_ = EngineState::Idle;
    bool latched_ = false; // the E-STOP holds the run of the runner in use
    QString lastRunSignature_;

    ArenaView* arena_ = nullptr;
    NoticeBanner* banner_ = nullptr;
    TrialControlsPanel* controls_ = nullptr;
    WorldModelsPanel* models_ = nullptr;
    LearningCurvesView* curves_ = nullptr;
    RobotsTableModel* robotsModel_ = nullptr;

    QComboBox* focus_ = nullptr;
    QComboBox* heatLeg_ = nullptr;
    QSpinBox* rows_ = nullptr;
    QSpinBox* cols_ = nullptr;
    QDoubleSpinBox* cellSide_ = nullptr;
    QSpinBox* homeRobot_ = nullptr;
    QActionGroup* tools_ = nullptr;
    QList<QAction*> editActions_;
    QAction* undoAction_ = nullptr;
    QAction* releaseAction_ = nullptr;
    MazeChangeTiming changeTiming_ = MazeChangeTiming::NextDecision;
    QActionGroup* changeTimingGroup_ = nullptr;
    QAction* redoAction_ = nullptr;
    QList<QWidget*> editWidgets_;
    QMenu* viewMenu_ = nullptr;

    StatusFields* status_ = nullptr;
    EmergencyStopKey* escape_ = nullptr;
    std::vector<RunCauseNotice> faults_;
    std::optional<RunCause> stopCause_; // why the run in the window stopped (Stop, hardware Pause)
    // The last run's picture (arrows, robots table) while a maze edit hides it: shown again when
    // the maze and the team are the run's again (Undo), dropped when a new run starts.
    TeamSnapshotPtr learned_;
    // The Messages dock and the run's record for its progress and summary.
    QPlainTextEdit* log_ = nullptr;
    QLineEdit* sessionField_ = nullptr;
    QString lastLogged_;
    int runNumber_ = 0;
    int runTrials_ = 0;
    int runRobots_ = 0;
    std::vector<LegRecord> runLegs_;
    QElapsedTimer runClock_;
    bool runSummarized_ = true;
    bool recordingFailed_ = false; // the run's files could not all be written
    // The run a resume continues, until its runStarted (which then keeps the status bar's
    // "Resumed run N … at decision D" rather than replacing it with "Run N started").
    std::optional<int> resumedRun_;
    Confirm confirm_;
    OpenFolder openFolder_;
};

} // namespace coopdyna
