#include "vision/CalibrationFile.h"

#include "files/JsonObjectText.h"
#include "files/TextFileReader.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>
#include <cmath>

namespace coopdyna {

namespace {

double number(const QJsonValue& v, const std::string& where) {
    if (!v.isDouble()) throw JsonFieldError(where + " must be a number");
    const double d = v.toDouble();
    if (!std::isfinite(d)) throw JsonFieldError(where + " is not finite");
    return d;
}

QJsonArray array(const QJsonValue& v, const std::string& where, qsizetype size = -1) {
    if (!v.isArray()) throw JsonFieldError(where + " must be an array");
    const QJsonArray a = v.toArray();
    if (size >= 0 && a.size() != size)
        throw JsonFieldError(where + " must have " + std::to_string(size) + " elements, not " +
                             std::to_string(a.size()));
    return a;
}

} // namespace

QByteArray calibrationToJson(const Calibration& c) {
    QJsonObject root;
    root["image_size"] = QJsonArray{c.imageWidth, c.imageHeight};
    QJsonArray points;
    for (const auto& p : c.pairs)
        points.append(QJsonObject{
            {"u", p.image.x()}, {"v", p.image.y()}, {"x", p.ground.x()}, {"y", p.ground.y()}});
    root["points"] = points;
    QJsonArray rows;
    const Eigen::Matrix3d& h = c.homography.imageToGround();
    for (int r = 0; r < 3; ++r)
        rows.append(QJsonArray{h(r, 0), h(r, 1), h(r, 2)});
    root["H"] = rows;
    QJsonArray residuals;
    for (const double r : c.residualsPx)
        residuals.append(r);
    root["residuals_px"] = residuals;
    root["rms_px"] = c.rmsPx;
    if (c.camera) root["camera"] = intrinsicsToJsonObject(*c.camera);
    return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

CalibrationLoad calibrationFromJson(const QByteArray& json, const std::string& source) {
    CalibrationLoad out;
    const JsonObjectParse parse = parseJsonObject(json, source);
    if (!parse.object) {
        out.error = parse.error;
        return out;
    }
    try {
        const QJsonObject& root = *parse.object;
        Calibration c;
        const QJsonArray size = array(root["image_size"], "image_size", 2);
        const double w = number(size[0], "image_size[0]"), hgt = number(size[1], "image_size[1]");
        if (w < 0 || hgt < 0 || w != std::floor(w) || hgt != std::floor(hgt) || w > 1e6 ||
            hgt > 1e6)
            throw JsonFieldError("image_size must hold two non-negative whole numbers");
        c.imageWidth = static_cast<int>(w);
        c.imageHeight = static_cast<int>(hgt);
        const QJsonArray rows = array(root["H"], "H", 3);
        Eigen::Matrix3d h;
        for (int r = 0; r < 3; ++r) {
            const QJsonArray row = array(rows[r], "H[" + std::to_string(r) + "]", 3);
            for (int k = 0; k < 3; ++k)
                h(r, k) = number(row[k], "H[" + std::to_string(r) + "][" + std::to_string(k) + "]");
        }
        const double det = h.determinant();
        // An all-zero H passed the relative test (0 < 0 is false), and a tiny-scaled H has a
        // determinant that underflows: refuse both, and anything whose inverse is not finite.
        const double scale = h.cwiseAbs().maxCoeff();
        if (!std::isfinite(det) || scale == 0 || std::abs(det) < 1e-15 * std::pow(scale, 3))
            throw JsonFieldError("H is singular");
        c.homography = PlaneHomography(h);
        if (!c.homography.groundToImage().allFinite())
            throw JsonFieldError("H is singular or badly scaled");
        const QJsonArray points = array(root["points"], "points");
        for (qsizetype i = 0; i < points.size(); ++i) {
            const std::string where = "points[" + std::to_string(i) + "]";
            if (!points[i].isObject())
                throw JsonFieldError(where + " must be an object with u, v, x, y");
            const QJsonObject p = points[i].toObject();
            c.pairs.push_back(
                {Eigen::Vector2d(number(p["u"], where + ".u"), number(p["v"], where + ".v")),
                 Eigen::Vector2d(number(p["x"], where + ".x"), number(p["y"], where + ".y"))});
        }
        if (!root.contains("rms_px")) throw JsonFieldError("rms_px is missing");
        c.rmsPx = number(root["rms_px"], "rms_px");
        // Files written before lens calibration have no "camera": raw pixels then.
        if (root.contains("camera")) {
            if (!root["camera"].isObject())
                throw JsonFieldError("camera must be an object (the lens intrinsics)");
            c.camera = intrinsicsFromJsonObject(root["camera"].toObject(), "camera.");
        }
        c.residualsPx = reprojectionResidualsPx(c.homography, c.pairs, c.camera);
        c.inliers.assign(c.pairs.size(), true);
        out.calibration = std::move(c);
    } catch (const JsonFieldError& e) {
        out.error = source + ": " + e.what();
    }
    return out;
}

CalibrationLoad loadCalibrationFile(const QString& path) {
    const TextFile file = readTextFile(path);
    if (!file.error.empty()) return {std::nullopt, file.error};
    return calibrationFromJson(QByteArray::fromStdString(file.text), path.toStdString());
}

std::string saveCalibrationFile(const Calibration& calibration, const QString& path) {
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly))
        return path.toStdString() + ": cannot write: " + file.errorString().toStdString();
    file.write(calibrationToJson(calibration));
    if (!file.commit())
        return path.toStdString() + ": cannot write: " + file.errorString().toStdString();
    return {};
}

} // namespace coopdyna
