// The operator's playback of a recorded session (docs/recording.md): the team rebuilt at any
// decision on a `replay` thread and shown in the arena view, the world models, the robots table and
// the learning curves (the legs ended by then); a timeline marked with the run's trials, leg ends,
// deadlocks, pauses, faults, E-STOPs and maze changes, to scrub; play and pause at 0.25x to 64x the
// recorded pace, a step forward or back, a jump to a trial, a choice of the session's runs. Nothing
// in it changes a run (`coopdyna --replay SESSION [--run N]`, File > Open recording).
#pragma once

#include "TeamSnapshot.h"
#include "files/RecordingFile.h"
#include "files/RecordingMarks.h"
#include "replay/RunReplay.h"

#include <QElapsedTimer>
#include <QMainWindow>
#include <QThread>
#include <atomic>
#include <memory>
#include <optional>

class QComboBox;
class QLabel;
class QPushButton;
class QTableView;
class QTimer;

namespace coopdyna {

class ArenaView;
class LearningCurvesView;
class ReplayTimeline;
class RobotsTableModel;
class WorldModelsPanel;

// Rebuilds the team on its own thread; of the seeks asked for while one runs only the newest is
// served.
class ReplayWorker : public QObject {
    Q_OBJECT
public:
    ReplayWorker(std::shared_ptr<const Recording> recording, std::size_t run);
    // From any thread: the next seek to serve (-1: none, the worker is being replaced).
    void request(long k) { latest_.store(k); }
public slots:
    void serve(long k);
signals:
    void ready(long k, coopdyna::TeamSnapshotPtr snapshot, QString problem);

private:
    std::shared_ptr<const Recording> recording_;
    std::size_t run_;
    std::unique_ptr<replay::RunReplay> replay_;
    std::vector<double> headings_;
    std::atomic<long> latest_{-1};
};

class ReplayWindow : public QMainWindow {
    Q_OBJECT
public:
    // Run `run` of `directory`'s recording (its last run record of that number; nullopt: the last
    // run); nullptr and `error` when it cannot be read, holds no decisions (a session from before
    // the format: `error` is its notice) or has no run `run`.
    static std::unique_ptr<ReplayWindow> open(const QString& directory, QString& error,
                                              QWidget* parent = nullptr,
                                              std::optional<int> run = std::nullopt);
    ReplayWindow(std::shared_ptr<const Recording> recording, std::size_t run,
                 QWidget* parent = nullptr);
    ~ReplayWindow() override;

    long decisions() const { return decisions_; }
    long shown() const { return shown_; } // the decision record on screen (-1: none yet)
    bool playing() const;
    double speed() const { return speed_; }
    ArenaView* arenaView() const { return arena_; }
    ReplayTimeline* timeline() const { return timeline_; }
    WorldModelsPanel* worldModels() const { return models_; }
    RobotsTableModel* robotsModel() const { return robotsModel_; }
    QTableView* robotsTable() const { return robotsTable_; }
    LearningCurvesView* curves() const { return curves_; }
    QComboBox* runBox() const { return runBox_; }
    QComboBox* trialBox() const { return trialBox_; }
    QPushButton* playButton() const { return playButton_; }
    QPushButton* stepBackButton() const { return backButton_; }
    QPushButton* stepButton() const { return forwardButton_; }
    // The run shown: which of the recording's runs, and its marks and legs.
    std::size_t run() const { return run_; }
    const Recording& recording() const { return *recording_; }
    const RunTimeline& runTimeline() const { return timelineData_; }
    // The legs the learning curves show (those ended by the decision shown).
    const std::vector<LegRecord>& curveLegs() const { return curveLegs_; }
    // The first decision record of trial `trial`, or -1.
    long trialStart(int trial) const;

    void seekTo(long k);
    void play();
    void pause();
    void setSpeed(double speed); // 0.25 .. 64
    void step(int delta);
    void jumpToTrial(int trial);
    // Shows another of the recording's runs (from its end).
    void setRun(std::size_t run);

signals:
    void shownChanged(long k);
    void requested(long k); // to the worker

private:
    void onReady(long k, const TeamSnapshotPtr& snapshot, const QString& problem);
    void onTick();
    void updateLabel();
    void updateCurves(const TeamSnapshot& team);
    void startWorker();

    std::shared_ptr<const Recording> recording_;
    std::size_t run_;
    long decisions_ = 0;
    RunTimeline timelineData_;
    std::vector<double> seconds_;              // per decision record (1-based: [k - 1])
    std::vector<std::pair<int, long>> trials_; // (trial, first decision record)
    QThread thread_;
    ReplayWorker* worker_ = nullptr; // lives on thread_
    long generation_ = 0;            // which worker's snapshots are shown (one per run chosen)
    ArenaView* arena_;
    WorldModelsPanel* models_;
    LearningCurvesView* curves_;
    RobotsTableModel* robotsModel_;
    QTableView* robotsTable_;
    ReplayTimeline* timeline_;
    QComboBox* runBox_;
    QPushButton* playButton_;
    QPushButton* backButton_;
    QPushButton* forwardButton_;
    QComboBox* speedBox_;
    QComboBox* trialBox_;
    QLabel* label_;
    QLabel* notices_;
    std::vector<LegRecord> curveLegs_;
    QTimer* timer_;
    QElapsedTimer playClock_;
    double playFrom_ = 0; // the recorded seconds where playing began
    double speed_ = 1;
    long target_ = 0;
    long inFlight_ = -1;
    long shown_ = -1;
    QString problem_;
};

} // namespace coopdyna
