#include "ReplayWindow.h"

#include "ArenaView.h"
#include "ReplaySnapshot.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QTimer>
#include <QVBoxLayout>
#include <charconv>

namespace coopdyna {

ReplayWorker::ReplayWorker(std::shared_ptr<const Recording> recording, std::size_t run)
    : recording_(std::move(recording)), run_(run) {}

void ReplayWorker::serve(long k) {
    if (k != latest_.load()) return; // a newer seek is queued behind this one
    const RecordedRun& run = recording_->runs[run_];
    if (!replay_)
        replay_ = std::make_unique<replay::RunReplay>(recording_->index, run.indexRun, run.maze,
                                                      run.config, recording_->path.toStdString());
    const std::string problem = replay_->seek(k);
    auto snap = std::make_shared<TeamSnapshot>(replaySnapshot(
        *replay_, recording_->index, recording_->index.runs[run.indexRun], k, headings_));
    emit ready(k, std::move(snap), QString::fromStdString(problem));
}

std::unique_ptr<ReplayWindow> ReplayWindow::open(const QString& directory, QString& error,
                                                 QWidget* parent) {
    std::optional<Recording> rec = openRecording(directory, error);
    if (!rec) return nullptr;
    if (rec->path.isEmpty() || rec->runs.empty()) {
        error = rec->notices.isEmpty() ? QStringLiteral("%1: no run was recorded").arg(directory)
                                       : rec->notices.join(QStringLiteral("; "));
        return nullptr;
    }
    auto shared = std::make_shared<const Recording>(std::move(*rec));
    const std::size_t last = shared->runs.size() - 1;
    return std::make_unique<ReplayWindow>(shared, last, parent);
}

ReplayWindow::ReplayWindow(std::shared_ptr<const Recording> recording, std::size_t run,
                           QWidget* parent)
    : QMainWindow(parent), recording_(std::move(recording)), run_(run),
      worker_(new ReplayWorker(recording_, run)), arena_(new ArenaView),
      timeline_(new QSlider(Qt::Horizontal)), playButton_(new QPushButton(tr("Play"))),
      speedBox_(new QComboBox), trialBox_(new QComboBox), label_(new QLabel),
      timer_(new QTimer(this)) {
    const RecordedRun& rr = recording_->runs[run_];
    const replay::RunIndex& ri = recording_->index.runs[rr.indexRun];
    decisions_ = static_cast<long>(ri.decisions.size());
    int leading = 0;
    long k = 0;
    for (std::size_t e = ri.first; e < ri.end; ++e) {
        const replay::RecordEntry& entry = recording_->index.entries[e];
        if (entry.kind == 't') leading = static_cast<int>(entry.tick);
        if (entry.kind != 'd') continue;
        ++k;
        if (trials_.empty() || trials_.back().first != leading) trials_.emplace_back(leading, k);
        // "d TICK SECONDS ...": the recorded time of the decision.
        const std::string_view t = entry.text;
        const std::size_t a = t.find(' ', 2) + 1;
        const std::size_t b = std::min(t.find(' ', a), t.size());
        double s = 0;
        std::from_chars(t.data() + a, t.data() + b, s);
        seconds_.push_back(s);
    }
    setWindowTitle(
        tr("coopdyna replay: %1 (run %2, read only)").arg(recording_->directory).arg(rr.run));
    arena_->setMaze(rr.maze);
    arena_->setEditingEnabled(false);
    arena_->setFocusRobots({1});
    timeline_->setRange(0, static_cast<int>(decisions_));
    for (double s : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0})
        speedBox_->addItem(QStringLiteral("%1x").arg(s), s);
    speedBox_->setCurrentIndex(2);
    for (const auto& [trial, first] : trials_)
        trialBox_->addItem(tr("trial %1").arg(trial), trial);
    auto* back = new QPushButton(tr("Step back"));
    auto* forward = new QPushButton(tr("Step"));
    auto* controls = new QHBoxLayout;
    controls->addWidget(playButton_);
    controls->addWidget(back);
    controls->addWidget(forward);
    controls->addWidget(new QLabel(tr("Speed")));
    controls->addWidget(speedBox_);
    controls->addWidget(new QLabel(tr("Jump to")));
    controls->addWidget(trialBox_);
    controls->addWidget(label_, 1);
    auto* central = new QWidget;
    auto* layout = new QVBoxLayout(central);
    layout->addWidget(arena_, 1);
    layout->addWidget(timeline_);
    layout->addLayout(controls);
    setCentralWidget(central);
    resize(900, 700);

    worker_->moveToThread(&thread_);
    thread_.setObjectName(QStringLiteral("replay"));
    connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
    connect(this, &ReplayWindow::requested, worker_, &ReplayWorker::serve, Qt::QueuedConnection);
    connect(worker_, &ReplayWorker::ready, this, &ReplayWindow::onReady, Qt::QueuedConnection);
    thread_.start();

    connect(timeline_, &QSlider::valueChanged, this, [this](int v) {
        if (v != target_) seekTo(v);
    });
    connect(playButton_, &QPushButton::clicked, this, [this] { playing() ? pause() : play(); });
    connect(back, &QPushButton::clicked, this, [this] { step(-1); });
    connect(forward, &QPushButton::clicked, this, [this] { step(1); });
    connect(speedBox_, &QComboBox::currentIndexChanged, this,
            [this](int i) { setSpeed(speedBox_->itemData(i).toDouble()); });
    connect(trialBox_, &QComboBox::activated, this,
            [this](int i) { jumpToTrial(trialBox_->itemData(i).toInt()); });
    timer_->setInterval(40);
    connect(timer_, &QTimer::timeout, this, &ReplayWindow::onTick);
    seekTo(decisions_); // the run as it ended
}

ReplayWindow::~ReplayWindow() {
    thread_.quit();
    thread_.wait();
}

bool ReplayWindow::playing() const {
    return timer_->isActive();
}

long ReplayWindow::trialStart(int trial) const {
    for (const auto& [t, first] : trials_)
        if (t == trial) return first;
    return -1;
}

void ReplayWindow::seekTo(long k) {
    target_ = std::clamp(k, 0L, decisions_);
    if (timeline_->value() != target_) {
        const QSignalBlocker block(timeline_);
        timeline_->setValue(static_cast<int>(target_));
    }
    if (inFlight_ >= 0) return; // asked for once the running seek is back
    inFlight_ = target_;
    worker_->request(target_);
    emit requested(target_);
}

void ReplayWindow::onReady(long k, const TeamSnapshotPtr& snapshot, const QString& problem) {
    inFlight_ = -1;
    shown_ = k;
    problem_ = problem;
    arena_->setTeam(snapshot);
    updateLabel();
    emit shownChanged(k);
    if (k != target_) seekTo(target_);
}

void ReplayWindow::updateLabel() {
    const TeamSnapshotPtr& team = arena_->team();
    QString text = tr("decision %1 of %2").arg(shown_).arg(decisions_);
    if (team) {
        int trial = 0;
        for (const RobotSnapshot& r : team->robots)
            trial = std::max(trial, r.trial);
        text += tr(", tick %1, trial %2").arg(team->tick).arg(trial);
    }
    if (shown_ > 0 && shown_ <= static_cast<long>(seconds_.size()))
        text += tr(", %1 s").arg(seconds_[static_cast<std::size_t>(shown_ - 1)], 0, 'f', 1);
    if (!problem_.isEmpty()) text += tr(" — the recording differs here: %1").arg(problem_);
    label_->setText(text);
}

void ReplayWindow::play() {
    if (target_ >= decisions_) seekTo(0);
    playFrom_ = target_ > 0 ? seconds_[static_cast<std::size_t>(target_ - 1)] : 0.0;
    playClock_.start();
    playButton_->setText(tr("Pause"));
    timer_->start();
}

void ReplayWindow::pause() {
    timer_->stop();
    playButton_->setText(tr("Play"));
}

void ReplayWindow::setSpeed(double speed) {
    if (playing()) { // the pace changes from here on
        playFrom_ = target_ > 0 ? seconds_[static_cast<std::size_t>(target_ - 1)] : 0.0;
        playClock_.start();
    }
    speed_ = std::clamp(speed, 0.25, 64.0);
    const int i = speedBox_->findData(speed_);
    if (i >= 0 && i != speedBox_->currentIndex()) {
        const QSignalBlocker block(speedBox_);
        speedBox_->setCurrentIndex(i);
    }
}

void ReplayWindow::step(int delta) {
    pause();
    seekTo(target_ + delta);
}

void ReplayWindow::jumpToTrial(int trial) {
    const long k = trialStart(trial);
    if (k >= 0) seekTo(k);
}

// At the recorded pace times the speed: the last decision whose time has come (at least one more
// per tick when the recording has no time: a run at full speed).
void ReplayWindow::onTick() {
    const double now = playFrom_ + speed_ * static_cast<double>(playClock_.elapsed()) / 1000.0;
    long k = target_;
    while (k < decisions_ && seconds_[static_cast<std::size_t>(k)] <= now)
        ++k;
    if (k == target_ && k < decisions_ && seconds_.back() <= 0.0) ++k;
    if (k != target_) seekTo(k);
    if (target_ >= decisions_) pause();
}

} // namespace coopdyna
