// The operator's playback of a recorded session (docs/recording.md): the team rebuilt at any
// decision on a `replay` thread and shown in the arena view, a timeline to scrub, play and pause at
// 0.25x to 64x the recorded pace, a step forward or back, a jump to a trial. Nothing in it changes
// a run (`coopdyna --replay SESSION`, File > Open recording).
#pragma once

#include "TeamSnapshot.h"
#include "files/RecordingFile.h"
#include "replay/RunReplay.h"

#include <QElapsedTimer>
#include <QMainWindow>
#include <QThread>
#include <atomic>
#include <memory>

class QComboBox;
class QLabel;
class QPushButton;
class QSlider;
class QTimer;

namespace coopdyna {

class ArenaView;

// Rebuilds the team on its own thread; of the seeks asked for while one runs only the newest is
// served.
class ReplayWorker : public QObject {
    Q_OBJECT
public:
    ReplayWorker(std::shared_ptr<const Recording> recording, std::size_t run);
    // From any thread: the next seek to serve.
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
    // The last run of `directory`'s recording; nullptr and `error` when it cannot be read or holds
    // no decisions (a session from before the format: `error` is its notice).
    static std::unique_ptr<ReplayWindow> open(const QString& directory, QString& error,
                                              QWidget* parent = nullptr);
    ReplayWindow(std::shared_ptr<const Recording> recording, std::size_t run,
                 QWidget* parent = nullptr);
    ~ReplayWindow() override;

    long decisions() const { return decisions_; }
    long shown() const { return shown_; } // the decision record on screen (-1: none yet)
    bool playing() const;
    double speed() const { return speed_; }
    ArenaView* arenaView() const { return arena_; }
    QSlider* timeline() const { return timeline_; }
    // The first decision record of trial `trial`, or -1.
    long trialStart(int trial) const;

    void seekTo(long k);
    void play();
    void pause();
    void setSpeed(double speed); // 0.25 .. 64
    void step(int delta);
    void jumpToTrial(int trial);

signals:
    void shownChanged(long k);
    void requested(long k); // to the worker

private:
    void onReady(long k, const TeamSnapshotPtr& snapshot, const QString& problem);
    void onTick();
    void updateLabel();

    std::shared_ptr<const Recording> recording_;
    std::size_t run_;
    long decisions_ = 0;
    std::vector<double> seconds_;              // per decision record (1-based: [k - 1])
    std::vector<std::pair<int, long>> trials_; // (trial, first decision record)
    QThread thread_;
    ReplayWorker* worker_; // lives on thread_
    ArenaView* arena_;
    QSlider* timeline_;
    QPushButton* playButton_;
    QComboBox* speedBox_;
    QComboBox* trialBox_;
    QLabel* label_;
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
