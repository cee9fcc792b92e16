#include "ReplayWindow.h"

#include "ArenaView.h"
#include "LearningCurvesView.h"
#include "ReplaySnapshot.h"
#include "ReplayTimeline.h"
#include "RobotColours.h"
#include "RobotsTableModel.h"
#include "WorldModelsPanel.h"

#include <QAction>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeySequence>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSplitter>
#include <QTableView>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>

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
                                                 QWidget* parent, std::optional<int> run) {
    std::optional<Recording> rec = openRecording(directory, error);
    if (!rec) return nullptr;
    if (rec->path.isEmpty() || rec->runs.empty()) {
        error = rec->notices.isEmpty() ? QStringLiteral("%1: no run was recorded").arg(directory)
                                       : rec->notices.join(QStringLiteral("; "));
        return nullptr;
    }
    std::size_t chosen = rec->runs.size() - 1;
    if (run) {
        QStringList have;
        std::optional<std::size_t> found;
        for (std::size_t i = 0; i < rec->runs.size(); ++i) {
            have << QString::number(rec->runs[i].run);
            if (rec->runs[i].run == *run) found = i; // a resumed run: its last part
        }
        have.removeDuplicates();
        if (!found) {
            error = QStringLiteral("--run %1: %2 has no run %1 (its runs: %3)")
                        .arg(*run)
                        .arg(recordingPath(directory), have.join(QStringLiteral(", ")));
            return nullptr;
        }
        chosen = *found;
    }
    auto shared = std::make_shared<const Recording>(std::move(*rec));
    return std::make_unique<ReplayWindow>(shared, chosen, parent);
}

namespace {

// A mark's lane and colour on the timeline.
TimelineMark timelineMark(const RecordingMark& m) {
    TimelineMark t;
    t.value = m.decision;
    t.text = m.text;
    switch (m.kind) {
    case RecordingMarkKind::Trial:
        t.colour = QColor(60, 60, 60);
        break;
    case RecordingMarkKind::LegEnd:
        t.lane = 1;
        t.colour = robotColour(m.robot);
        break;
    case RecordingMarkKind::Deadlock:
        t.lane = 1;
        t.colour = QColor(120, 0, 160);
        break;
    case RecordingMarkKind::MazeChange:
        t.colour = QColor(0, 110, 220);
        break;
    case RecordingMarkKind::Pause:
        t.colour = QColor(230, 150, 0);
        break;
    case RecordingMarkKind::Stop:
        t.colour = QColor(120, 120, 120);
        break;
    case RecordingMarkKind::Fault:
        t.colour = QColor(220, 40, 40);
        break;
    case RecordingMarkKind::EmergencyStop:
        t.colour = QColor(170, 0, 0);
        break;
    case RecordingMarkKind::Placement:
        t.colour = QColor(0, 150, 80);
        break;
    }
    return t;
}

} // namespace

ReplayWindow::ReplayWindow(std::shared_ptr<const Recording> recording, std::size_t run,
                           QWidget* parent)
    : QMainWindow(parent), recording_(std::move(recording)), run_(run), arena_(new ArenaView),
      models_(new WorldModelsPanel), curves_(new LearningCurvesView),
      robotsModel_(new RobotsTableModel(this)), robotsTable_(new QTableView),
      timeline_(new ReplayTimeline), runBox_(new QComboBox),
      playButton_(new QPushButton(tr("Play"))), backButton_(new QPushButton(tr("Step back"))),
      forwardButton_(new QPushButton(tr("Step"))), speedBox_(new QComboBox),
      trialBox_(new QComboBox), label_(new QLabel), notices_(new QLabel), timer_(new QTimer(this)) {
    arena_->setEditingEnabled(false);
    arena_->setFocusRobots({1});
    robotsTable_->setModel(robotsModel_);
    robotsTable_->verticalHeader()->hide();
    robotsTable_->setSelectionBehavior(QAbstractItemView::SelectRows);
    robotsTable_->horizontalHeader()->setStretchLastSection(true);
    robotsTable_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    robotsTable_->setAlternatingRowColors(true);
    auto* modelsScroll = new QScrollArea;
    modelsScroll->setWidget(models_);
    modelsScroll->setWidgetResizable(true);
    modelsScroll->setFrameShape(QFrame::NoFrame);
    // The arena and the world models above, the learning curves and the robots table below, as in
    // the station's window.
    auto* top = new QSplitter(Qt::Horizontal);
    top->addWidget(arena_);
    top->addWidget(modelsScroll);
    top->setStretchFactor(0, 3);
    top->setStretchFactor(1, 2);
    auto* bottom = new QSplitter(Qt::Horizontal);
    bottom->addWidget(curves_);
    bottom->addWidget(robotsTable_);
    auto* panes = new QSplitter(Qt::Vertical);
    panes->addWidget(top);
    panes->addWidget(bottom);
    panes->setStretchFactor(0, 3);
    panes->setStretchFactor(1, 2);

    for (std::size_t i = 0; i < recording_->runs.size(); ++i) {
        const RecordedRun& r = recording_->runs[i];
        bool resumed = false;
        for (std::size_t j = 0; j < i; ++j)
            resumed = resumed || recording_->runs[j].run == r.run;
        runBox_->addItem(resumed ? tr("run %1 (resumed)").arg(r.run) : tr("run %1").arg(r.run),
                         static_cast<qulonglong>(i));
    }
    runBox_->setEnabled(recording_->runs.size() > 1);
    runBox_->setToolTip(tr("The session's recorded runs"));
    for (double s : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0})
        speedBox_->addItem(QStringLiteral("%1x").arg(s), s);
    speedBox_->setCurrentIndex(2);
    playButton_->setToolTip(tr("Play or pause (Space)"));
    backButton_->setToolTip(tr("One decision back (Left)"));
    forwardButton_->setToolTip(tr("One decision on (Right)"));
    timeline_->setToolTip(QString()); // its own, per mark
    auto* controls = new QHBoxLayout;
    controls->addWidget(runBox_);
    controls->addWidget(playButton_);
    controls->addWidget(backButton_);
    controls->addWidget(forwardButton_);
    controls->addWidget(new QLabel(tr("Speed")));
    controls->addWidget(speedBox_);
    controls->addWidget(new QLabel(tr("Jump to")));
    controls->addWidget(trialBox_);
    controls->addWidget(label_, 1);
    notices_->setWordWrap(true);
    notices_->setStyleSheet(QStringLiteral("color: #8a5a00"));
    auto* central = new QWidget;
    auto* layout = new QVBoxLayout(central);
    layout->addWidget(panes, 1);
    layout->addWidget(timeline_);
    layout->addLayout(controls);
    layout->addWidget(notices_);
    setCentralWidget(central);
    resize(1200, 860);

    thread_.setObjectName(QStringLiteral("replay"));
    thread_.start();

    connect(timeline_, &QSlider::valueChanged, this, [this](int v) {
        if (v != target_) seekTo(v);
    });
    connect(playButton_, &QPushButton::clicked, this, [this] { playing() ? pause() : play(); });
    connect(backButton_, &QPushButton::clicked, this, [this] { step(-1); });
    connect(forwardButton_, &QPushButton::clicked, this, [this] { step(1); });
    connect(speedBox_, &QComboBox::currentIndexChanged, this,
            [this](int i) { setSpeed(speedBox_->itemData(i).toDouble()); });
    connect(trialBox_, &QComboBox::activated, this,
            [this](int i) { jumpToTrial(trialBox_->itemData(i).toInt()); });
    connect(runBox_, &QComboBox::activated, this,
            [this](int i) { setRun(runBox_->itemData(i).toULongLong()); });
    // The keys of a player: Space plays or pauses, Left and Right step.
    const auto key = [this](const QKeySequence& keys, auto slot) {
        auto* a = new QAction(this);
        a->setShortcut(keys);
        a->setShortcutContext(Qt::WindowShortcut);
        connect(a, &QAction::triggered, this, slot);
        addAction(a);
    };
    key(QKeySequence(Qt::Key_Space), [this] { playing() ? pause() : play(); });
    key(QKeySequence(Qt::Key_Left), [this] { step(-1); });
    key(QKeySequence(Qt::Key_Right), [this] { step(1); });
    timer_->setInterval(40);
    connect(timer_, &QTimer::timeout, this, &ReplayWindow::onTick);
    setRun(run_);
}

void ReplayWindow::startWorker() {
    if (worker_) { // its queued seeks are skipped, its snapshots no longer shown
        disconnect(this, &ReplayWindow::requested, worker_, nullptr);
        worker_->request(-1);
        worker_->deleteLater();
    }
    ++generation_;
    worker_ = new ReplayWorker(recording_, run_);
    worker_->moveToThread(&thread_);
    connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
    connect(this, &ReplayWindow::requested, worker_, &ReplayWorker::serve, Qt::QueuedConnection);
    connect(
        worker_, &ReplayWorker::ready, this,
        [this, generation = generation_](long k, const TeamSnapshotPtr& snap, const QString& p) {
            if (generation == generation_) onReady(k, snap, p);
        },
        Qt::QueuedConnection);
}

void ReplayWindow::setRun(std::size_t run) {
    if (run >= recording_->runs.size()) return;
    pause();
    run_ = run;
    const RecordedRun& rr = recording_->runs[run_];
    timelineData_ = coopdyna::runTimeline(*recording_, run_);
    seconds_ = timelineData_.seconds;
    trials_ = timelineData_.trials;
    decisions_ = static_cast<long>(seconds_.size());
    setWindowTitle(
        tr("coopdyna replay: %1 (run %2, read only)").arg(recording_->directory).arg(rr.run));
    if (runBox_->currentIndex() != static_cast<int>(run_)) {
        const QSignalBlocker block(runBox_);
        runBox_->setCurrentIndex(static_cast<int>(run_));
    }
    arena_->setMaze(rr.maze);
    arena_->setTeam(nullptr);
    models_->setTeam(nullptr);
    robotsModel_->setTeam(nullptr);
    curves_->clear();
    curveLegs_.clear();
    std::vector<TimelineMark> marks;
    marks.reserve(timelineData_.marks.size());
    for (const RecordingMark& m : timelineData_.marks)
        marks.push_back(timelineMark(m));
    {
        const QSignalBlocker block(timeline_);
        timeline_->setRange(0, static_cast<int>(decisions_));
    }
    timeline_->setMarks(std::move(marks));
    trialBox_->clear();
    for (const auto& [trial, first] : trials_)
        trialBox_->addItem(tr("trial %1").arg(trial), trial);
    QStringList notices = recording_->notices;
    notices << timelineData_.notices;
    notices_->setText(notices.join(QLatin1Char('\n')));
    notices_->setVisible(!notices.isEmpty());
    shown_ = -1;
    inFlight_ = -1;
    target_ = -1;
    problem_.clear();
    startWorker();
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
    models_->setTeam(snapshot);
    robotsModel_->setTeam(snapshot);
    if (snapshot) updateCurves(*snapshot);
    updateLabel();
    emit shownChanged(k);
    if (k != target_) seekTo(target_);
}

// The curves of the legs that had ended at the decision shown (rebuilt only when that set changes).
void ReplayWindow::updateCurves(const TeamSnapshot& team) {
    const RecordedRun& rr = recording_->runs[run_];
    std::vector<LegRecord> legs = legsEndedAt(team, timelineData_.legs, rr.config.symmetric());
    const auto same = [](const LegRecord& a, const LegRecord& b) {
        return a.robot == b.robot && a.trial == b.trial && a.leg == b.leg && a.steps == b.steps;
    };
    if (legs.size() == curveLegs_.size() &&
        std::equal(legs.begin(), legs.end(), curveLegs_.begin(), same))
        return;
    curveLegs_ = std::move(legs);
    curves_->clear();
    for (const LegRecord& leg : curveLegs_)
        curves_->addLeg(leg);
}

void ReplayWindow::updateLabel() {
    const TeamSnapshotPtr& team = arena_->team();
    QString text = tr("decision %1 of %2").arg(shown_).arg(decisions_);
    if (team) {
        int trial = 0;
        for (const RobotSnapshot& r : team->robots)
            trial = std::max(trial, r.trial);
        text += tr(", tick %1, trial %2").arg(team->tick).arg(trial);
        // Jump to follows the trial shown.
        if (const int i = trialBox_->findData(trial); i >= 0 && i != trialBox_->currentIndex()) {
            const QSignalBlocker block(trialBox_);
            trialBox_->setCurrentIndex(i);
        }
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
