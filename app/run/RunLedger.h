// One session's run lifecycle bookkeeping, shared by the grid executor (EngineWorker) and the rig
// session (RigBackend): the run and trial numbers, the recorder on its own thread (legs, events,
// checkpoints written in post order), a resume read on its own thread and continued on the cut
// legs.csv, and each cause reported once.
#pragma once

#include "RecorderThread.h"
#include "RunCauseText.h"
#include "TrialSetup.h"
#include "files/SessionRecorder.h"

#include <QObject>
#include <QStringList>
#include <QThread>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

namespace coopdyna {

struct SessionResume;

// An executor's checkpoint text (experiment/Checkpoint.h) and the thread it was written on.
struct CheckpointText {
    std::string text;
    QString madeOn;
};
using CheckpointTextPtr = std::shared_ptr<const CheckpointText>;
// writeCheckpoint(executor) on the calling thread.
CheckpointTextPtr checkpointText(const GridExecutor& executor);

class RunLedger : public QObject {
    Q_OBJECT
public:
    // Lives on the thread of its owner (the UI thread for the rig, the engine thread for the
    // grid); every call comes from there.
    explicit RunLedger(SessionKind kind, QObject* parent = nullptr);
    ~RunLedger() override; // waits for a resume being read; writes what is posted

    int run() const { return run_; }
    // Which trial of the run this is (each stop moves it on): what an engine's thread queued for
    // an earlier trial can be told apart.
    long trial() const { return trial_; }
    void nextTrial() { ++trial_; }
    bool recording() const { return recorder_ != nullptr; }
    QString directory() const; // the session folder, or empty when nothing is recorded

    // Run run()+1 of `setup` begins: the recorder opens on its folder (none without one), the
    // causes reported so far are forgotten; recorded: the run's maze and parameters, then `more`
    // (the rig's calibration and its line), then the start's checkpoint, of a fresh executor of
    // the run built on the recorder thread (the start is a consistency point: nothing has moved).
    void beginRun(const TrialSetup& setup, std::function<QString(SessionRecorder&)> more = {});
    // Continues `resume`'s run: legs.csv is cut to the rows its checkpoint counts and recorded on
    // (capped legs counted on from the checkpoint's), `event` the first line. Returns what went
    // wrong (nothing changed then).
    QString continueRun(const SessionResume& resume, const SessionEvent& event);
    // Reads and checks `directory`'s checkpoint, maze and legs on the `resume-reader` thread;
    // `done` gets the result (or nullptr and the error) on this object's thread. Read after the
    // writes posted so far. Returns false (nothing started) while another resume is being read.
    bool readResume(const QString& directory,
                    std::function<void(std::shared_ptr<SessionResume>, QString)> done);
    // The thread that read the last resume's files (tests).
    QString resumeReadThread() const { return resumeReadThread_; }

    // An events.log line (files/SessionEventLog.h).
    void record(const SessionEvent& event) {
        if (recorder_)
            recorder_->post([event](SessionRecorder& r) { return r.recordEvent(event); });
    }
    void recordLeg(const LegRecord& leg);
    // Whole records for recording.log (docs/recording.md), after what was posted before.
    void recordDecisions(std::string records);
    // The checkpoint of run `run`'s trial `trial` to the recorder, after what was posted before
    // (the legs it counts); dropped for another run, or for an earlier trial unless `last` (a
    // stopped trial's last look).
    void postCheckpoint(int run, long trial, CheckpointTextPtr text, bool last = false);
    // `then` on this object's thread once everything posted so far is written (or at once when
    // nothing is recorded, queued behind what is pending).
    void afterWrites(std::function<void()> then);
    // Blocks until everything posted so far is written (tests, shutdown).
    void flush();
    // Writes what is posted and ends the recorder thread (the owner's destructor).
    void close();

    // errorOccurred(cause, message) unless `cause` was reported since the run began (or since it
    // was cleared): a full disk would otherwise fail every leg and flood the UI's queue.
    void reportOnce(RunCause cause, const QString& message);
    void clearReported(RunCause cause);
    void clearReported() { reported_.clear(); }

    // Tests: the threads that wrote the session's files, and those on which the checkpoint texts
    // written so far were made (in order).
    QStringList writerThreads();
    QStringList checkpointTextThreads() const;

signals:
    void errorOccurred(coopdyna::RunCause cause, QString message);

private:
    void openRecorder(const QString& directory);
    void startReader(const QString& directory,
                     std::function<void(std::shared_ptr<SessionResume>, QString)> done);

    SessionKind kind_;
    int run_ = 0;
    long trial_ = 0;
    ExperimentConfig config_; // the run's, for the checkpoints' options line
    std::unique_ptr<RecorderThread> recorder_;
    std::unique_ptr<QThread> resumeReader_;
    bool resumeQueued_ = false; // a resume waits for the writes before it
    QString resumeReadThread_;
    QList<RunCause> reported_;
    mutable std::mutex threadsMutex_;
    QStringList checkpointThreads_; // appended on the recorder thread
};

} // namespace coopdyna
