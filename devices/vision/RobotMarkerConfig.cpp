#include "vision/RobotMarkerConfig.h"

#include "files/JsonObjectText.h"
#include "files/TextFileReader.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace coopdyna {

namespace {

double positive(const QJsonObject& o, const char* key, const std::string& where) {
    const QJsonValue v = o[key];
    if (!v.isDouble()) throw JsonFieldError(where + "." + key + " must be a number (metres)");
    const double d = v.toDouble();
    if (!std::isfinite(d) || d <= 0 || d > 10)
        throw JsonFieldError(where + "." + key + " must be in (0, 10] metres");
    return d;
}

Rgb rgb(const QJsonValue& v, const std::string& where) {
    if (!v.isArray() || v.toArray().size() != 3) throw JsonFieldError(where + " must be [r, g, b]");
    Rgb out{};
    for (int i = 0; i < 3; ++i) {
        const QJsonValue c = v.toArray()[i];
        const double d = c.toDouble(-1);
        if (!c.isDouble() || d < 0 || d > 255 || d != std::floor(d))
            throw JsonFieldError(where + "[" + std::to_string(i) +
                                 "] must be a whole number 0..255");
        out[i] = static_cast<int>(d);
    }
    return out;
}

std::string rgbText(const Rgb& c) {
    return "[" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) +
           "]";
}

const std::vector<std::pair<const char*, ArucoDictionaryInfo>>& arucoDictionaries() {
    // cv::aruco::PREDEFINED_DICTIONARY_NAME, in its order (OpenCV 4.6).
    static const std::vector<std::pair<const char*, ArucoDictionaryInfo>> table{
        {"DICT_4X4_50", {0, 50}},
        {"DICT_4X4_100", {1, 100}},
        {"DICT_4X4_250", {2, 250}},
        {"DICT_4X4_1000", {3, 1000}},
        {"DICT_5X5_50", {4, 50}},
        {"DICT_5X5_100", {5, 100}},
        {"DICT_5X5_250", {6, 250}},
        {"DICT_5X5_1000", {7, 1000}},
        {"DICT_6X6_50", {8, 50}},
        {"DICT_6X6_100", {9, 100}},
        {"DICT_6X6_250", {10, 250}},
        {"DICT_6X6_1000", {11, 1000}},
        {"DICT_7X7_50", {12, 50}},
        {"DICT_7X7_100", {13, 100}},
        {"DICT_7X7_250", {14, 250}},
        {"DICT_7X7_1000", {15, 1000}},
        {"DICT_ARUCO_ORIGINAL", {16, 1024}},
        {"DICT_APRILTAG_16h5", {17, 30}},
        {"DICT_APRILTAG_25h9", {18, 35}},
        {"DICT_APRILTAG_36h10", {19, 2320}},
        {"DICT_APRILTAG_36h11", {20, 587}},
    };
    return table;
}

void validate(const RobotMarkerConfig& config) {
    const MarkerGeometry& m = config.marker;
    const bool aruco = config.usesAruco();
    if (!aruco && m.frontOffset + m.frontDiameter / 2 >= m.bodyDiameter / 2)
        throw JsonFieldError(
            "marker: the front dot (offset + diameter/2) must lie inside the body disc");
    if (config.robots.empty()) throw JsonFieldError("robots: at least one robot is needed");
    std::set<int> ids, markers;
    std::set<std::string> names;
    for (std::size_t i = 0; i < config.robots.size(); ++i) {
        const RobotMarker& r = config.robots[i];
        const std::string where = "robots[" + std::to_string(i) + "]";
        if (!ids.insert(r.id).second)
            throw JsonFieldError(where + ": duplicate id " + std::to_string(r.id));
        if (!names.insert(r.name).second)
            throw JsonFieldError(where + ": duplicate name '" + r.name + "'");
        if (aruco) {
            // An ArUco robot is told by its marker's ID: no colours to check.
            if (!markers.insert(r.arucoId).second)
                throw JsonFieldError(where + ".aruco_id " + std::to_string(r.arucoId) +
                                     " is already another robot's");
            continue;
        }
        for (const auto& [colour, label] :
             {std::pair{r.bodyRgb, "body_rgb"}, std::pair{r.frontRgb, "front_rgb"}}) {
            const Hsv hsv = rgbToHsv(colour);
            if (hsv.saturation < kMinMarkerSaturation || hsv.value < 0.45)
                throw JsonFieldError(where + "." + label + " " + rgbText(colour) +
                                     " is too grey or dark to segment by colour");
        }
    }
}

} // namespace

Hsv rgbToHsv(const Rgb& c) {
    const double r = c[0] / 255.0, g = c[1] / 255.0, b = c[2] / 255.0;
    const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), d = mx - mn;
    Hsv out;
    out.value = mx;
    out.saturation = mx > 0 ? d / mx : 0;
    if (d > 0) {
        double h = 0;
        if (mx == r)
            h = std::fmod((g - b) / d, 6.0);
        else if (mx == g)
            h = (b - r) / d + 2;
        else
            h = (r - g) / d + 4;
        h *= 60;
        out.hueDeg = h < 0 ? h + 360 : h;
    }
    return out;
}

double hueDistanceDeg(double a, double b) {
    const double d = std::fmod(std::abs(a - b), 360.0);
    return std::min(d, 360.0 - d);
}

std::optional<ArucoDictionaryInfo> arucoDictionaryByName(const std::string& name) {
    for (const auto& [n, info] : arucoDictionaries())
        if (name == n) return info;
    return std::nullopt;
}

std::string arucoDictionaryNames() {
    std::string out;
    for (const auto& entry : arucoDictionaries())
        out += (out.empty() ? "" : ", ") + std::string(entry.first);
    return out;
}

RobotConfigLoad robotMarkerConfigFromJson(const QByteArray& json, const std::string& source) {
    RobotConfigLoad out;
    const JsonObjectParse parse = parseJsonObject(json, source);
    if (!parse.object) {
        out.error = parse.error;
        return out;
    }
    try {
        const QJsonObject& root = *parse.object;
        RobotMarkerConfig c;
        if (!root["marker"].isObject()) throw JsonFieldError("marker must be an object");
        const QJsonObject m = root["marker"].toObject();
        std::optional<ArucoDictionaryInfo> aruco;
        if (m.contains("aruco_dictionary")) {
            if (!m["aruco_dictionary"].isString())
                throw JsonFieldError(
                    "marker.aruco_dictionary must be a string (e.g. \"DICT_4X4_50\")");
            c.marker.arucoDictionary = m["aruco_dictionary"].toString().toStdString();
            aruco = arucoDictionaryByName(c.marker.arucoDictionary);
            if (!aruco)
                throw JsonFieldError("marker.aruco_dictionary: unknown dictionary '" +
                                     c.marker.arucoDictionary +
                                     "' (known: " + arucoDictionaryNames() + ")");
            if (!m.contains("aruco_side_m"))
                throw JsonFieldError("marker.aruco_side_m is missing (the marker's side, metres)");
            c.marker.arucoSide = positive(m, "aruco_side_m", "marker");
        } else {
            if (m.contains("aruco_side_m"))
                throw JsonFieldError("marker.aruco_side_m needs marker.aruco_dictionary");
            c.marker.bodyDiameter = positive(m, "body_diameter_m", "marker");
            c.marker.frontDiameter = positive(m, "front_diameter_m", "marker");
            c.marker.frontOffset = positive(m, "front_offset_m", "marker");
        }
        if (!root["robots"].isArray()) throw JsonFieldError("robots must be an array");
        const QJsonArray robots = root["robots"].toArray();
        for (qsizetype i = 0; i < robots.size(); ++i) {
            const std::string where = "robots[" + std::to_string(i) + "]";
            if (!robots[i].isObject()) throw JsonFieldError(where + " must be an object");
            const QJsonObject r = robots[i].toObject();
            RobotMarker robot;
            const double id = r["id"].toDouble(-1);
            if (!r["id"].isDouble() || id < 1 || id > 1000 || id != std::floor(id))
                throw JsonFieldError(where + ".id must be a whole number 1..1000");
            robot.id = static_cast<int>(id);
            if (!r["name"].isString() || r["name"].toString().isEmpty())
                throw JsonFieldError(where + ".name must be a non-empty string");
            robot.name = r["name"].toString().toStdString();
            if (aruco) {
                const double marker = r["aruco_id"].toDouble(-1);
                if (!r.contains("aruco_id"))
                    throw JsonFieldError(where +
                                         ".aruco_id is missing (marker.aruco_dictionary is set)");
                if (!r["aruco_id"].isDouble() || marker < 0 || marker >= aruco->markers ||
                    marker != std::floor(marker))
                    throw JsonFieldError(where + ".aruco_id must be a whole number 0.." +
                                         std::to_string(aruco->markers - 1) + " (" +
                                         c.marker.arucoDictionary + ")");
                robot.arucoId = static_cast<int>(marker);
            } else {
                if (r.contains("aruco_id"))
                    throw JsonFieldError(where + ".aruco_id needs marker.aruco_dictionary");
                robot.bodyRgb = rgb(r["body_rgb"], where + ".body_rgb");
                robot.frontRgb = rgb(r["front_rgb"], where + ".front_rgb");
            }
            c.robots.push_back(std::move(robot));
        }
        validate(c);
        out.config = std::move(c);
    } catch (const JsonFieldError& e) {
        out.error = source + ": " + e.what();
    }
    return out;
}

RobotConfigLoad loadRobotMarkerConfig(const QString& path) {
    const TextFile file = readTextFile(path);
    if (!file.error.empty()) return {std::nullopt, file.error};
    return robotMarkerConfigFromJson(QByteArray::fromStdString(file.text), path.toStdString());
}

QByteArray robotMarkerConfigToJson(const RobotMarkerConfig& c) {
    const auto arr = [](const Rgb& x) { return QJsonArray{x[0], x[1], x[2]}; };
    QJsonArray robots;
    for (const auto& r : c.robots)
        if (c.usesAruco())
            robots.append(QJsonObject{
                {"id", r.id}, {"name", QString::fromStdString(r.name)}, {"aruco_id", r.arucoId}});
        else
            robots.append(QJsonObject{{"id", r.id},
                                      {"name", QString::fromStdString(r.name)},
                                      {"body_rgb", arr(r.bodyRgb)},
                                      {"front_rgb", arr(r.frontRgb)}});
    const QJsonObject marker =
        c.usesAruco()
            ? QJsonObject{{"aruco_dictionary", QString::fromStdString(c.marker.arucoDictionary)},
                          {"aruco_side_m", c.marker.arucoSide}}
            : QJsonObject{{"body_diameter_m", c.marker.bodyDiameter},
                          {"front_diameter_m", c.marker.frontDiameter},
                          {"front_offset_m", c.marker.frontOffset}};
    return QJsonDocument(QJsonObject{{"marker", marker}, {"robots", robots}})
        .toJson(QJsonDocument::Indented);
}

RobotMarkerConfig defaultRobotMarkerConfig() {
    RobotMarkerConfig c;
    c.robots = {{1, "blue", {40, 80, 220}, {240, 220, 30}},
                {2, "red", {210, 40, 40}, {240, 220, 30}}};
    return c;
}

} // namespace coopdyna
