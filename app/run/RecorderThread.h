// The session recorder on its own `recorder` thread (the grid executor and both rigs): leg rows,
// events and checkpoints are written in the order they are posted, none on the UI or engine thread
// (a big team's checkpoint is megabytes).
#pragma once

#include "files/SessionRecorder.h"

#include <QObject>
#include <QStringList>
#include <QThread>
#include <functional>
#include <memory>

namespace coopdyna {

class RecorderThread : public QObject {
    Q_OBJECT
public:
    explicit RecorderThread(QString directory, QObject* parent = nullptr);
    // Writes what is still queued, then ends the thread.
    ~RecorderThread() override;

    const QString& directory() const { return directory_; }
    // Runs `write` with the recorder on its thread, after everything posted before; a non-empty
    // result (what went wrong) comes back as failed().
    void post(std::function<QString(SessionRecorder&)> write);
    // Blocks until everything posted so far is written (tests; shutdown).
    void flush();
    // The threads the recorder has written on (tests: only `recorder`).
    QStringList writerThreads();

signals:
    void failed(QString error);

private:
    QString directory_;
    QThread thread_;
    QObject* host_; // lives on thread_
    std::shared_ptr<SessionRecorder> recorder_;
};

} // namespace coopdyna
