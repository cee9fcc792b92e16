// Names a video source as the operator types it (device index, /dev/videoN, file, URL) and opens
// it.
#pragma once

#include <QString>
#include <opencv2/videoio.hpp>
#include <string>

namespace coopdyna {

struct VideoSourceSpec {
    enum class Kind { Device, File, Url };
    Kind kind = Kind::File;
    int device = 0;       // for Device
    std::string location; // for File and Url
    bool isLive() const { return kind != Kind::File; }
    std::string describe() const;
};

// "0".."99" and "/dev/videoN" are devices; "scheme://..." is a URL; anything else a file.
VideoSourceSpec parseVideoSource(const QString& text);

// Opens `spec` into `capture`; returns false if OpenCV cannot open it.
bool openVideoSource(const VideoSourceSpec& spec, cv::VideoCapture& capture);

} // namespace coopdyna
