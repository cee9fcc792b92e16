// libFuzzer target: the calibration points reader either accepts (and then the points, written back
// as `u v x y` lines, read back identically) or refuses with `fuzz:LINE:COL:` inside the input.
#include "vision/CalibrationPointsFormat.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace coopdyna;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    std::vector<PointPair> points;
    try {
        points = parseCalibrationPoints(text, "fuzz");
    } catch (const PointsFormatError& e) {
        const long lines = std::count(text.begin(), text.end(), '\n') + 1;
        const std::string prefix =
            "fuzz:" + std::to_string(e.line()) + ":" + std::to_string(e.column()) + ": ";
        if (e.line() < 1 || e.line() > lines || e.column() < 1) std::abort();
        if (std::string_view(e.what()).substr(0, prefix.size()) != prefix) std::abort();
        return 0;
    }
    std::string again;
    char buf[128];
    for (const PointPair& p : points) {
        std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g\n", p.image.x(), p.image.y(),
                      p.ground.x(), p.ground.y());
        again += buf;
    }
    const std::vector<PointPair> back = parseCalibrationPoints(again, "again");
    if (back.size() != points.size()) std::abort();
    for (std::size_t i = 0; i < back.size(); ++i)
        if (back[i].image != points[i].image || back[i].ground != points[i].ground) std::abort();
    return 0;
}
