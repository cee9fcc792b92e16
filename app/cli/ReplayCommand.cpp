#include "cli/ReplayCommand.h"

#include "ArenaPainter.h"
#include "ReplaySnapshot.h"
#include "TeamSnapshot.h"
#include "cli/CliSupport.h"
#include "experiment/Checkpoint.h"
#include "files/RecordingFile.h"
#include "files/SessionResume.h"
#include "replay/RunReplay.h"

#include <QDir>
#include <QFile>
#include <QImage>
#include <QPainter>
#include <QSaveFile>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace coopdyna::cli {

namespace {

// "TRIAL:DECISION" (the DECISION-th decision of the team's trial TRIAL, 1-based), "DECISION"
// (the DECISION-th decision of the run), "end" or "start".
long decisionAt(const replay::RunReplay& run, const QString& text, const char* option) {
    if (text == "end") return run.decisions();
    if (text == "start") return 0;
    bool ok = false;
    const QStringList parts = text.split(':');
    if (parts.size() == 1) {
        const long k = parts[0].toLong(&ok);
        if (!ok || k < 0 || k > run.decisions())
            throw BadInput(std::string("--") + option + ": '" + text.toStdString() +
                           "' is not a decision from 0 to " + std::to_string(run.decisions()));
        return k;
    }
    bool ok2 = false;
    const int trial = parts.size() == 2 ? parts[0].toInt(&ok) : 0;
    const long decision = parts.size() == 2 ? parts[1].toLong(&ok2) : 0;
    if (!ok || !ok2 || trial < 1 || decision < 1)
        throw BadInput(std::string("--") + option + ": '" + text.toStdString() +
                       "' is not TRIAL:DECISION (both from 1), DECISION, start or end");
    const long k = run.decisionOfTrial(trial, decision);
    if (k < 0)
        throw BadInput(std::string("--") + option + ": the recording has no decision " +
                       std::to_string(decision) + " in trial " + std::to_string(trial));
    return k;
}

QImage render(const TeamSnapshot& snap, QSize size) {
    QImage image(size, QImage::Format_RGB32);
    image.fill(Qt::white);
    QPainter painter(&image);
    const QTransform t =
        ArenaPainter::fitTopDown(snap.maze, QRectF(QPointF(0, 0), QSizeF(size)), 12);
    ArenaScene scene;
    scene.maze = &snap.maze;
    scene.team = &snap;
    scene.focusRobots = {1};
    ArenaPainter::paint(painter, t, scene);
    painter.setPen(Qt::black);
    painter.drawText(QRectF(4, 2, size.width() - 8, 14), Qt::AlignLeft | Qt::AlignTop,
                     QStringLiteral("run %1  decision %2").arg(snap.run).arg(snap.tick));
    return image;
}

// Each robot's tables as <dir>/robot-N.csv: one row per cell (its world model, the four policy
// values and both evaluations), and the whole team's state as <dir>/team-checkpoint.txt.
void exportTables(const GridExecutor& ex, const QString& dir) {
    if (!QDir().mkpath(dir)) throw BadInput(dir.toStdString() + ": cannot create the folder");
    const GridShape shape = ex.maze().shape();
    for (std::size_t r = 0; r < ex.robots().size(); ++r) {
        const DynaAgent& a = ex.robots()[r].agent;
        std::string csv = "row,col,knowledge,w_up,w_right,w_down,w_left,v_forward,v_back\n";
        for (int i = 0; i < shape.cellCount(); ++i) {
            const Cell c = shape.cellAt(i);
            const CellKnowledge k = a.model().knowledge(i);
            csv += std::to_string(c.row) + "," + std::to_string(c.col) + "," +
                   (k == CellKnowledge::Free       ? "free"
                    : k == CellKnowledge::Obstacle ? "obstacle"
                                                   : "unknown");
            std::string values;
            for (Action act : {Action::Up, Action::Right, Action::Down, Action::Left})
                appendFloat(values, a.policy().value(i, act));
            appendFloat(values, a.evaluation(Leg::Forward)[static_cast<std::size_t>(i)]);
            appendFloat(values, a.evaluation(Leg::Back)[static_cast<std::size_t>(i)]);
            for (char& ch : values)
                if (ch == ' ') ch = ',';
            csv += values + "\n";
        }
        QSaveFile file(QDir(dir).filePath(QStringLiteral("robot-%1.csv").arg(r + 1)));
        if (!file.open(QIODevice::WriteOnly) ||
            file.write(csv.data(), static_cast<qint64>(csv.size())) !=
                static_cast<qint64>(csv.size()) ||
            !file.commit())
            throw BadInput(file.fileName().toStdString() + ": cannot write");
    }
    const std::string text = writeCheckpoint(ex);
    QSaveFile file(QDir(dir).filePath(QStringLiteral("team-checkpoint.txt")));
    if (!file.open(QIODevice::WriteOnly) ||
        file.write(text.data(), static_cast<qint64>(text.size())) !=
            static_cast<qint64>(text.size()) ||
        !file.commit())
        throw BadInput(file.fileName().toStdString() + ": cannot write");
}

cv::Mat toMat(const QImage& image) {
    const QImage rgb = image.convertToFormat(QImage::Format_RGB888);
    cv::Mat mat(rgb.height(), rgb.width(), CV_8UC3, const_cast<uchar*>(rgb.constBits()),
                static_cast<std::size_t>(rgb.bytesPerLine()));
    cv::Mat bgr;
    cv::cvtColor(mat, bgr, cv::COLOR_RGB2BGR);
    return bgr;
}

} // namespace

int runReplayCommand(const QStringList& args) {
    QCommandLineParser p;
    p.setApplicationDescription(
        "Replays a recorded session (a folder the window or `run --record` wrote): every decision "
        "re-derived from the recording, the team rebuilt exactly at any moment "
        "(docs/recording.md).");
    p.addHelpOption();
    p.addPositionalArgument("session", "The session folder.");
    p.addOptions({
        {"run", "The run to replay (default: the last one recorded).", "N"},
        {"verify",
         "Re-derive every decision and check each recorded checkpoint byte for byte; exit 1 at "
         "the first difference, naming the decision."},
        {"at",
         "The moment: TRIAL:DECISION (the DECISION-th decision of the team's trial TRIAL), "
         "DECISION (of the run), start or end (default).",
         "MOMENT", "end"},
        {"snapshot", "Write the arena view at --at as a PNG.", "FILE"},
        {"export-tables", "Write each robot's tables at --at as DIR/robot-N.csv.", "DIR"},
        {"video", "Write the arena view from --from to --to, one frame per decision, as a video.",
         "FILE"},
        {"from", "--video: the first moment (default start).", "MOMENT", "start"},
        {"to", "--video: the last moment (default end).", "MOMENT", "end"},
        {"fps", "--video: frames (decisions) per second (default 10).", "N", "10"},
        {"size", "--snapshot, --video: the image's width and height in pixels (default 640).", "PX",
         "640"},
    });
    if (!p.parse(args)) throw BadInput(p.errorText().toStdString()); // takes the positional session
    if (p.isSet("help")) {
        printHelp(p, "replay");
        return kExitOk;
    }
    const QStringList positional = p.positionalArguments();
    if (positional.size() != 1) throw BadInput("give one SESSION folder");
    const QString session = positional[0];
    QString error;
    std::optional<Recording> rec = openRecording(session, error);
    if (!rec) throw BadInput(error.toStdString());
    for (const QString& notice : rec->notices)
        std::fprintf(stderr, "replay: notice: %s\n", qPrintable(notice));
    if (rec->path.isEmpty()) {
        // A session from before the format: what it holds is where it stopped.
        if (p.isSet("verify")) {
            std::fprintf(stderr, "replay: %s: nothing to verify (no decisions were recorded)\n",
                         qPrintable(session));
            return kExitFailure;
        }
        if (!rec->checkpointRun) throw BadInput(session.toStdString() + ": nothing to replay");
        if (p.value("at") != "end")
            throw BadInput("--at: this session holds only its last checkpoint (--at end)");
        const RecordedRun& run = rec->runs.front();
        GridExecutor ex(run.maze, run.config, run.run);
        restoreCheckpoint(ex, rec->checkpointText, sessionCheckpointPath(session).toStdString());
        if (p.isSet("export-tables")) exportTables(ex, p.value("export-tables"));
        std::printf("run %d at its last checkpoint, decision %ld\n", run.run, ex.ticks());
        return kExitOk;
    }
    if (rec->runs.empty()) throw BadInput(rec->path.toStdString() + ": no run was recorded");
    const std::string source = rec->path.toStdString();

    if (p.isSet("verify")) {
        // Every run (or the one asked for), from its start.
        bool all = true;
        for (const RecordedRun& run : rec->runs) {
            if (p.isSet("run") && p.value("run").toInt() != run.run) continue;
            replay::RunReplay replay(rec->index, run.indexRun, run.maze, run.config, source);
            long checkpoints = 0;
            long decisions = 0;
            const std::string difference = replay.verify(&checkpoints, &decisions);
            if (!difference.empty()) {
                std::fprintf(stderr, "replay: run %d: %s\n", run.run, difference.c_str());
                return kExitFailure;
            }
            std::printf("run %d (%s): %ld decisions re-derived, %ld checkpoints reproduced byte "
                        "for byte\n",
                        run.run, run.rig ? "rig" : "grid", decisions, checkpoints);
            all = all && true;
        }
        if (!all) return kExitFailure;
        if (!p.isSet("snapshot") && !p.isSet("export-tables") && !p.isSet("video")) return kExitOk;
    }

    const RecordedRun* chosen = &rec->runs.back();
    if (p.isSet("run")) {
        chosen = nullptr;
        for (const RecordedRun& run : rec->runs)
            if (QString::number(run.run) == p.value("run")) chosen = &run;
        if (!chosen)
            throw BadInput("--run: the recording has no run " + p.value("run").toStdString());
    }
    replay::RunReplay replay(rec->index, chosen->indexRun, chosen->maze, chosen->config, source);
    const replay::RunIndex& runIndex = rec->index.runs[chosen->indexRun];
    const int size = static_cast<int>(integerOption(p, "size", 64, 8192)) & ~1; // even: codecs
    std::vector<double> headings;
    const auto seekOrFail = [&](long k) {
        if (const std::string d = replay.seek(k); !d.empty()) {
            std::fprintf(stderr, "replay: run %d: %s\n", chosen->run, d.c_str());
            return false;
        }
        return true;
    };
    if (p.isSet("snapshot") || p.isSet("export-tables") || !p.isSet("video")) {
        const long k = decisionAt(replay, p.value("at"), "at");
        if (!seekOrFail(k)) return kExitFailure;
        if (p.isSet("export-tables")) exportTables(replay.executor(), p.value("export-tables"));
        if (p.isSet("snapshot")) {
            const QImage image = render(replaySnapshot(replay, rec->index, runIndex, k, headings),
                                        QSize(size, size));
            if (!image.save(p.value("snapshot"), "PNG"))
                throw BadInput(p.value("snapshot").toStdString() + ": cannot write");
        }
        std::printf("run %d at decision record %ld of %ld (decision %ld)\n", chosen->run, k,
                    replay.decisions(), replay.executor().ticks());
    }
    if (p.isSet("video")) {
        const long from = decisionAt(replay, p.value("from"), "from");
        const long to = decisionAt(replay, p.value("to"), "to");
        if (to < from) throw BadInput("--to comes before --from");
        const double fps = doubleOption(p, "fps");
        if (!(fps > 0)) throw BadInput("--fps: must be positive");
        cv::VideoWriter writer(p.value("video").toStdString(),
                               cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps,
                               cv::Size(size, size));
        if (!writer.isOpened())
            throw BadInput(p.value("video").toStdString() + ": OpenCV cannot write this video");
        headings.clear();
        for (long k = from; k <= to; ++k) {
            if (!seekOrFail(k)) return kExitFailure;
            writer.write(toMat(render(replaySnapshot(replay, rec->index, runIndex, k, headings),
                                      QSize(size, size))));
        }
        writer.release();
        std::printf("%s: %ld frames (decisions %ld to %ld)\n", qPrintable(p.value("video")),
                    to - from + 1, from, to);
    }
    return kExitOk;
}

} // namespace coopdyna::cli
