// The main window's reading aids: the Messages dock (every status and banner message of the
// session, the session folder with Copy), the Help menu (shortcuts, About), trial progress and the
// end-of-run summary.
#include "EmergencyStopKey.h"
#include "MainWindow.h"
#include "NoticeBanner.h"
#include "StatusFields.h"
#include "planners/PlannerRegistry.h"

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QDateTime>
#include <QDesktopServices>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QStatusBar>
#include <QTableWidget>
#include <QUrl>
#include <QVBoxLayout>
#include <algorithm>
#include <functional>
#include <map>

namespace coopdyna {

QWidget* MainWindow::buildMessagesPane() {
    auto* pane = new QWidget;
    auto* layout = new QVBoxLayout(pane);
    layout->setContentsMargins(4, 4, 4, 4);
    auto* row = new QHBoxLayout;
    row->addWidget(new QLabel(tr("Session folder")));
    sessionField_ = new QLineEdit;
    sessionField_->setObjectName(QStringLiteral("session-folder"));
    sessionField_->setReadOnly(true);
    row->addWidget(sessionField_, 1);
    auto* copy = new QPushButton(tr("Copy"));
    copy->setObjectName(QStringLiteral("session-folder-copy"));
    copy->setToolTip(tr("Copy the session folder's path to the clipboard"));
    row->addWidget(copy);
    auto* open = new QPushButton(tr("Open"));
    open->setToolTip(tr("Open the session folder in the file manager"));
    row->addWidget(open);
    layout->addLayout(row);
    log_ = new QPlainTextEdit;
    log_->setObjectName(QStringLiteral("messages-log"));
    log_->setReadOnly(true);
    log_->setMaximumBlockCount(5000);
    log_->setLineWrapMode(QPlainTextEdit::WidgetWidth);
    layout->addWidget(log_, 1);
    connect(copy, &QPushButton::clicked, this, [this] {
        QApplication::clipboard()->setText(sessionDirectory_);
        statusBar()->showMessage(tr("Copied %1").arg(sessionDirectory_), 5000);
    });
    connect(open, &QPushButton::clicked, this, &MainWindow::openSessionFolder);
    // Every status message, in full: in the log and, while it is the newest, in the bar's tooltip
    // (the bar itself has room for ~110 px of it beside the rates).
    connect(statusBar(), &QStatusBar::messageChanged, this, [this](const QString& message) {
        if (message.isEmpty()) return;
        statusBar()->setToolTip(
            tr("%1\n(every message of the session: View ▸ Messages)").arg(message));
        logMessage(message);
    });
    setSessionDirectory(sessionDirectory_);
    return pane;
}

void MainWindow::setSessionDirectory(const QString& directory) {
    sessionDirectory_ = directory;
    if (!sessionField_) return;
    sessionField_->setText(QDir::toNativeSeparators(directory));
    sessionField_->setToolTip(QFileInfo(directory).isDir()
                                  ? tr("The session's recording folder")
                                  : tr("The session's recording folder (made when a run starts)"));
    sessionField_->setCursorPosition(0);
}

void MainWindow::openSessionFolder() {
    if (!QFileInfo(sessionDirectory_).isDir()) {
        statusBar()->showMessage(
            tr("Nothing recorded yet: the session folder %1 is made when a run starts")
                .arg(sessionDirectory_),
            6000);
        return;
    }
    // Without a file manager nothing would happen: say where the folder is, and copy it.
    const bool opened = openFolder_
                            ? openFolder_(sessionDirectory_)
                            : QDesktopServices::openUrl(QUrl::fromLocalFile(sessionDirectory_));
    if (!opened) {
        QApplication::clipboard()->setText(sessionDirectory_);
        statusBar()->showMessage(
            tr("No file manager to open it: the session folder is %1 (copied to the clipboard)")
                .arg(sessionDirectory_),
            10000);
    }
}

void MainWindow::logMessage(const QString& message) {
    if (!log_ || message.isEmpty() || message == lastLogged_) return;
    lastLogged_ = message;
    log_->appendPlainText(QStringLiteral("%1  %2").arg(
        QDateTime::currentDateTime().toString(QStringLiteral("HH:mm:ss")), message));
}

QString MainWindow::messagesLog() const {
    return log_ ? log_->toPlainText() : QString();
}

void MainWindow::buildHelpMenu() {
    QMenu* help = menuBar()->addMenu(tr("&Help"));
    help->setObjectName(QStringLiteral("menu-help"));
    QAction* keys = help->addAction(tr("&Keyboard shortcuts"), this, &MainWindow::showShortcuts);
    keys->setObjectName(QStringLiteral("action-shortcuts"));
    keys->setShortcut(QKeySequence::HelpContents);
    QAction* about = help->addAction(tr("&About coopdyna"), this, &MainWindow::showAbout);
    about->setObjectName(QStringLiteral("action-about"));
}

// Every key of the window: the menus' shortcuts, read from the actions (so the list cannot drift
// from the keys), then the E-STOP keys and the mouse.
std::vector<std::pair<QString, QString>> MainWindow::shortcutList() const {
    std::vector<std::pair<QString, QString>> rows;
    rows.emplace_back(QStringLiteral("F12"),
                      tr("E-STOP: stops every robot at once, wherever the focus is"));
    rows.emplace_back(QStringLiteral("Esc"),
                      tr("E-STOP too, unless a menu, a dialog or a text field has the keyboard "
                         "(there it only closes or cancels)"));
    const std::function<void(const QMenu*, const QString&)> walk = [&](const QMenu* menu,
                                                                       const QString& path) {
        for (const QAction* a : menu->actions()) {
            const QString name =
                a->text().remove(QLatin1Char('&')).section(QLatin1Char('\t'), 0, 0);
            if (a->menu()) {
                walk(a->menu(), path + name + QStringLiteral(" ▸ "));
                continue;
            }
            QStringList keys;
            for (const QKeySequence& k : a->shortcuts())
                keys << k.toString(QKeySequence::NativeText);
            if (!keys.isEmpty()) rows.emplace_back(keys.join(QStringLiteral(", ")), path + name);
        }
    };
    for (const QAction* top : menuBar()->actions())
        if (top->menu())
            walk(top->menu(), top->text().remove(QLatin1Char('&')) + QStringLiteral(" ▸ "));
    rows.emplace_back(tr("Wheel"), tr("Arena: zoom about the cursor"));
    rows.emplace_back(tr("Middle drag, Ctrl+drag"), tr("Arena: pan"));
    rows.emplace_back(tr("Left / right drag"),
                      tr("Arena, Obstacles tool: paint / erase (the default tool, Look, edits "
                         "nothing)"));
    return rows;
}

void MainWindow::showShortcuts() {
    auto* dialog = findChild<QDialog*>(QStringLiteral("shortcuts-dialog"));
    if (!dialog) {
        dialog = new QDialog(this);
        dialog->setObjectName(QStringLiteral("shortcuts-dialog"));
        dialog->setWindowTitle(tr("Keyboard shortcuts — coopdyna"));
        auto* layout = new QVBoxLayout(dialog);
        const auto rows = shortcutList();
        auto* table = new QTableWidget(static_cast<int>(rows.size()), 2);
        table->setObjectName(QStringLiteral("shortcuts-table"));
        table->setHorizontalHeaderLabels({tr("Keys"), tr("What")});
        table->verticalHeader()->hide();
        table->setEditTriggers(QAbstractItemView::NoEditTriggers);
        table->setSelectionMode(QAbstractItemView::NoSelection);
        for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
            table->setItem(r, 0, new QTableWidgetItem(rows[static_cast<std::size_t>(r)].first));
            table->setItem(r, 1, new QTableWidgetItem(rows[static_cast<std::size_t>(r)].second));
        }
        table->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
        table->horizontalHeader()->setStretchLastSection(true);
        table->setWordWrap(true);
        table->resizeRowsToContents();
        layout->addWidget(table);
        auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
        connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::close);
        layout->addWidget(buttons);
        dialog->resize(640, 520);
    }
    dialog->show();
    dialog->raise();
}

QString MainWindow::aboutText() const {
    const QString version = QCoreApplication::applicationVersion().isEmpty()
                                ? tr("(version not set)")
                                : QCoreApplication::applicationVersion();
    QStringList titles; // the registered planners (PlannerRegistry)
    for (const PlannerInfo& info : registeredPlanners())
        titles << QString::fromStdString(info.title);
    const QString planners = titles.join(QStringLiteral(", "));
    return tr("<h3>coopdyna %1</h3>"
              "<p>An operator station for cooperative multi-robot reinforcement learning: it "
              "implements <i>Cooperative learning and planning for multiple robots</i> (Dyna "
              "with symmetric and cooperative learning) for a team of small differential-drive "
              "robots seen by an overhead camera, on a simulated rig, real hardware or the fast "
              "grid executor.</p>"
              "<p>Learning: Sutton's Dyna-PI (R. S. Sutton, <i>Integrated architectures for "
              "learning, planning, and reacting based on approximating dynamic programming</i>, "
              "ICML 1990); the planners: %3. Where this program departs from the "
              "paper, and how to run it as written (<tt>--rules paper</tt>): "
              "docs/paper-fidelity.md.</p>"
              "<p>Qt %2. Keys: Help ▸ Keyboard shortcuts (F1). E-STOP: F12 anywhere.</p>")
        .arg(version.toHtmlEscaped(), QString::fromLatin1(qVersion()), planners.toHtmlEscaped());
}

void MainWindow::showAbout() {
    auto* box = new QMessageBox(QMessageBox::Information, tr("About coopdyna"), aboutText(),
                                QMessageBox::Close, this);
    box->setObjectName(QStringLiteral("about-box"));
    box->setTextFormat(Qt::RichText);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
}

// "trial 3 of 5": the trial the slowest robot still on its trials is in.
void MainWindow::updateProgress(const TeamSnapshot& snapshot) {
    if (runTrials_ <= 0 || snapshot.robots.empty()) return;
    int trial = runTrials_;
    bool allDone = true;
    for (const RobotSnapshot& r : snapshot.robots)
        if (!r.finished) {
            allDone = false;
            trial = std::min(trial, std::clamp(r.trial, 1, runTrials_));
        }
    status_->setProgress(allDone ? tr("all %1 trials done").arg(runTrials_)
                                 : tr("trial %1 of %2").arg(trial).arg(runTrials_));
}

void MainWindow::noteLeg(const LegRecord& leg) {
    runLegs_.push_back(leg);
}

void MainWindow::beginRunRecord(int run, const ExperimentConfig& config) {
    runNumber_ = run;
    runTrials_ = config.trials;
    runRobots_ = config.robots;
    runLegs_.clear();
    runClock_.start();
    runSummarized_ = false;
    status_->setProgress(tr("trial 1 of %1").arg(runTrials_));
    banner_->clearCause(WindowCause::RunSummary);
}

// At the end of a run: what it did, in one paragraph (the banner, the log, the status bar).
QString MainWindow::runSummary(EngineState end) const {
    std::map<int, std::pair<long, int>> byTrial; // trial -> (steps, legs)
    int deadlocks = 0;
    int capped = 0;
    int legs = 0;
    for (const LegRecord& leg : runLegs_) {
        if (leg.run != runNumber_) continue;
        ++legs;
        auto& t = byTrial[leg.trial];
        t.first += leg.steps;
        ++t.second;
        deadlocks += leg.deadlocks;
        capped += leg.capped ? 1 : 0;
    }
    QStringList means;
    for (const auto& [trial, t] : byTrial)
        means << QStringLiteral("%1: %2").arg(trial).arg(
            QString::number(double(t.first) / std::max(1, t.second), 'f', 0));
    const QString how = end == EngineState::Finished  ? tr("finished")
                        : end == EngineState::Stopped ? tr("stopped")
                                                      : tr("ended by E-STOP");
    QString text = tr("Run %1 %2: %3 trials × %4 robots, %5 legs in %6 s")
                       .arg(runNumber_)
                       .arg(how)
                       .arg(runTrials_)
                       .arg(runRobots_)
                       .arg(legs)
                       .arg(runClock_.isValid() ? runClock_.elapsed() / 1000.0 : 0.0, 0, 'f', 1);
    if (end != EngineState::Finished && !status_->progressText().isEmpty())
        text += tr(" (at %1)").arg(status_->progressText());
    if (!means.isEmpty())
        text += tr("; mean steps per leg by trial: %1").arg(means.join(QStringLiteral(", ")));
    text += deadlocks == 1 ? tr("; 1 deadlock") : tr("; %1 deadlocks").arg(deadlocks);
    if (capped > 0)
        text += capped == 1 ? tr("; 1 leg cut at the step cap")
                            : tr("; %1 legs cut at the step cap").arg(capped);
    text += tr("; recorded in %1").arg(sessionDirectory_);
    return text;
}

} // namespace coopdyna
