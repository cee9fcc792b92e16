#include "vision/VideoSource.h"

#include <QFileInfo>
#include <QRegularExpression>
#include <vector>

namespace coopdyna {

std::string VideoSourceSpec::describe() const {
    switch (kind) {
    case Kind::Device:
        return "camera " + std::to_string(device);
    case Kind::Url:
        return location;
    case Kind::File:
        break;
    }
    return location;
}

VideoSourceSpec parseVideoSource(const QString& text) {
    VideoSourceSpec spec;
    static const QRegularExpression index(QStringLiteral("^(?:/dev/video)?([0-9]{1,2})$"));
    static const QRegularExpression url(QStringLiteral("^[A-Za-z][A-Za-z0-9+.-]*://"));
    if (const auto m = index.match(text); m.hasMatch()) {
        spec.kind = VideoSourceSpec::Kind::Device;
        spec.device = m.captured(1).toInt();
    } else if (url.match(text).hasMatch()) {
        spec.kind = VideoSourceSpec::Kind::Url;
        spec.location = text.toStdString();
    } else {
        spec.location = text.toStdString();
    }
    return spec;
}

bool openVideoSource(const VideoSourceSpec& spec, cv::VideoCapture& capture) {
    // Each kind goes to the backend made for it first (Debian's OpenCV would try GStreamer first
    // for everything, slowly and with warnings); CAP_ANY stays the fallback.
    if (spec.kind == VideoSourceSpec::Kind::Device)
        return capture.open(spec.device, cv::CAP_V4L2) || capture.open(spec.device, cv::CAP_ANY);
    if (spec.kind == VideoSourceSpec::Kind::Url) {
        // A stream that stops sending must not hold the capture thread (and with it shutdown) for
        // FFmpeg's default of 30 s per read: give up after 3 s and let the reopen backoff retry.
        const std::vector<int> params{cv::CAP_PROP_OPEN_TIMEOUT_MSEC, 5000,
                                      cv::CAP_PROP_READ_TIMEOUT_MSEC, 3000};
        return capture.open(spec.location, cv::CAP_FFMPEG, params);
    }
    // A file that is not there needs no backend to say so (an image sequence has a % pattern).
    const QString path = QString::fromStdString(spec.location);
    if (!path.contains(QLatin1Char('%')) && !QFileInfo::exists(path)) return false;
    return capture.open(spec.location, cv::CAP_FFMPEG) || capture.open(spec.location, cv::CAP_ANY);
}

} // namespace coopdyna
