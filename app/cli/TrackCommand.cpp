#include "cli/TrackCommand.h"

#include "cli/CliSupport.h"
#include "vision/CalibrationFile.h"
#include "vision/MarkerTracker.h"
#include "vision/RobotMarkerConfig.h"
#include "vision/VideoSource.h"

#include <QFile>
#include <chrono>
#include <cstdio>
#include <memory>

namespace coopdyna::cli {

namespace {

// The CSV goes to --out, or to stdout ahead of the final `frames: N` line.
class CsvSink {
public:
    explicit CsvSink(const QString& path) {
        if (path.isEmpty()) {
            file_.open(stdout, QIODevice::WriteOnly);
        } else {
            file_.setFileName(path);
            if (!file_.open(QIODevice::WriteOnly | QIODevice::Truncate | QIODevice::Text))
                throw BadInput(path.toStdString() +
                               ": cannot write: " + file_.errorString().toStdString());
        }
    }
    void line(const QByteArray& text) {
        file_.write(text);
        file_.write("\n");
    }
    void close() { file_.close(); }

private:
    QFile file_;
};

} // namespace

int runTrackCommand(const QStringList& args) {
    QCommandLineParser p;
    p.setApplicationDescription(
        "Tracks the robots' markers (two-colour discs, paper section 3.3, or ArUco) in a video\n"
        "and writes one CSV row per robot per frame: "
        "frame,time_s,robot,x_m,y_m,heading_rad,found");
    p.addHelpOption();
    p.addOptions({
        {"video", "A video file, a URL, or a camera index / /dev/videoN.", "SRC"},
        {"calibration", "The calibration JSON (coopdyna-cli calibrate --out).", "FILE"},
        {"robots", "The robots' markers (robots.json).", "FILE"},
        {"out", "Write the CSV to FILE (default: stdout).", "FILE"},
        {"max-frames", "Stop after N frames (default: until the end of the video).", "N"},
    });
    parseOrThrow(p, args);
    if (p.isSet("help")) {
        printHelp(p, "track");
        return kExitOk;
    }
    for (const char* required : {"video", "calibration", "robots"})
        if (!p.isSet(required)) throw BadInput(std::string("--") + required + " is required");
    const long long maxFrames =
        p.isSet("max-frames") ? integerOption(p, "max-frames", 1, 1LL << 40) : -1;

    const CalibrationLoad calibration = loadCalibrationFile(p.value("calibration"));
    if (!calibration.calibration) throw BadInput(calibration.error);
    const RobotConfigLoad robots = loadRobotMarkerConfig(p.value("robots"));
    if (!robots.config) throw BadInput(robots.error);
    std::unique_ptr<MarkerTracker> tracker;
    try {
        tracker =
            std::make_unique<MarkerTracker>(*robots.config, calibration.calibration->groundMap());
    } catch (const std::invalid_argument& e) {
        throw BadInput(p.value("robots").toStdString() + ": " + e.what());
    }

    const VideoSourceSpec source = parseVideoSource(p.value("video"));
    cv::VideoCapture capture;
    if (!openVideoSource(source, capture))
        throw BadInput("--video: cannot open " + source.describe());
    const double fileFps = capture.get(cv::CAP_PROP_FPS);

    CsvSink csv(p.value("out"));
    csv.line("frame,time_s,robot,x_m,y_m,heading_rad,found");
    const auto start = std::chrono::steady_clock::now();
    long long frames = 0;
    bool sizeChecked = false;
    cv::Mat frame;
    while (maxFrames < 0 || frames < maxFrames) {
        if (!capture.read(frame) || frame.empty()) break;
        if (!sizeChecked) {
            const Calibration& c = *calibration.calibration;
            if (c.imageWidth > 0 && (c.imageWidth != frame.cols || c.imageHeight != frame.rows))
                std::fprintf(stderr,
                             "coopdyna-cli track: warning: the calibration is for %dx%d, the video "
                             "is %dx%d\n",
                             c.imageWidth, c.imageHeight, frame.cols, frame.rows);
            sizeChecked = true;
        }
        // Files carry their own clock; live sources are stamped on arrival.
        const double t =
            !source.isLive() && fileFps > 0
                ? static_cast<double>(frames) / fileFps
                : std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (frame.type() != CV_8UC3)
            throw std::runtime_error("the video's frames are not 8-bit colour");
        for (const RobotObservation& o : tracker->track(frame, t)) {
            char row[256];
            if (o.found)
                std::snprintf(row, sizeof row, "%lld,%.4f,%d,%.5f,%.5f,%.5f,1", frames, t, o.id,
                              o.pose.x, o.pose.y, o.pose.heading);
            else
                std::snprintf(row, sizeof row, "%lld,%.4f,%d,,,,0", frames, t, o.id);
            csv.line(row);
        }
        ++frames;
    }
    csv.close();
    std::printf("frames: %lld\n", frames);
    return kExitOk;
}

} // namespace coopdyna::cli
