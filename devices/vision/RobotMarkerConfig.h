// The robots' two-colour markers as read from robots.json: marker geometry and each robot's
// colours.
#pragma once

#include <QByteArray>
#include <QString>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace coopdyna {

using Rgb = std::array<int, 3>;

struct MarkerGeometry {
    double bodyDiameter = 0.10;   // metres: the disc in the robot's identity colour
    double frontDiameter = 0.035; // the smaller dot ahead of the centre
    double frontOffset = 0.03; // from the body centre to the front dot's centre, along the heading
    // ArUco fiducials instead of colours: an OpenCV predefined dictionary (empty: colour markers)
    // and the side of the marker's black square in metres. The marker's left-to-right direction
    // (its corner 0 -> 1 edge) is the robot's heading.
    std::string arucoDictionary;
    double arucoSide = 0.09;
};

struct RobotMarker {
    int id = 0;
    std::string name;
    Rgb bodyRgb{};
    Rgb frontRgb{};
    int arucoId = -1; // the marker's ID in the dictionary (ArUco markers only)
};

struct RobotMarkerConfig {
    MarkerGeometry marker;
    std::vector<RobotMarker> robots;
    bool usesAruco() const { return !marker.arucoDictionary.empty(); }
};

// OpenCV's predefined ArUco dictionaries by name ("DICT_4X4_50", ...): the cv::aruco enum value and
// the number of markers, nullopt for an unknown name.
struct ArucoDictionaryInfo {
    int cvId = 0;
    int markers = 0;
};
std::optional<ArucoDictionaryInfo> arucoDictionaryByName(const std::string& name);
// The names arucoDictionaryByName knows, comma-separated (for error messages).
std::string arucoDictionaryNames();

// {"marker": {"body_diameter_m": .., "front_diameter_m": .., "front_offset_m": ..},
//  "robots": [{"id": 1, "name": "blue", "body_rgb": [r,g,b], "front_rgb": [r,g,b]}, ...]}
// or, for ArUco fiducials, {"marker": {"aruco_dictionary": "DICT_4X4_50", "aruco_side_m": 0.09},
//  "robots": [{"id": 1, "name": "a", "aruco_id": 0}, ...]} (colours and disc sizes not needed and
// not read; every robot needs a distinct aruco_id inside the dictionary).
// Refused: missing or mistyped keys, non-positive sizes, a front dot that does not fit inside the
// body disc, duplicate ids or names, a colour too grey or dark to segment. Whether the hues can be
// told apart depends on the tracker's tolerance: MarkerTracker checks that.
struct RobotConfigLoad {
    std::optional<RobotMarkerConfig> config;
    std::string error; // `SOURCE: what is wrong`
};

RobotConfigLoad robotMarkerConfigFromJson(const QByteArray& json, const std::string& source);
RobotConfigLoad loadRobotMarkerConfig(const QString& path);
QByteArray robotMarkerConfigToJson(const RobotMarkerConfig& config);

// The default two robots of the paper's rig: blue and red bodies with a yellow front dot.
RobotMarkerConfig defaultRobotMarkerConfig();

// Hue in degrees [0, 360) and saturation, value in [0, 1] of an RGB colour.
struct Hsv {
    double hueDeg = 0;
    double saturation = 0;
    double value = 0;
};
Hsv rgbToHsv(const Rgb& rgb);
double hueDistanceDeg(double a, double b);

inline constexpr double kMinMarkerSaturation = 0.45;

} // namespace coopdyna
