#include "vision/CameraIntrinsics.h"

#include "files/JsonObjectText.h"
#include "files/TextFileReader.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QSaveFile>
#include <cmath>
#include <opencv2/calib3d.hpp>

namespace coopdyna {

namespace {

cv::Matx33d toCv(const Eigen::Matrix3d& m) {
    cv::Matx33d out;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            out(r, c) = m(r, c);
    return out;
}

cv::Matx<double, 1, 5> coeffs(const CameraIntrinsics& c) {
    return {c.distCoeffs[0], c.distCoeffs[1], c.distCoeffs[2], c.distCoeffs[3], c.distCoeffs[4]};
}

double lensNumber(const QJsonValue& v, const std::string& where) {
    if (!v.isDouble()) throw JsonFieldError(where + " must be a number");
    const double d = v.toDouble();
    if (!std::isfinite(d)) throw JsonFieldError(where + " is not finite");
    return d;
}

QJsonArray lensArray(const QJsonValue& v, const std::string& where, qsizetype size) {
    if (!v.isArray()) throw JsonFieldError(where + " must be an array");
    const QJsonArray a = v.toArray();
    if (a.size() != size)
        throw JsonFieldError(where + " must have " + std::to_string(size) + " elements, not " +
                             std::to_string(a.size()));
    return a;
}

} // namespace

std::vector<Eigen::Vector2d>
CameraIntrinsics::undistort(const std::vector<Eigen::Vector2d>& raw) const {
    if (raw.empty()) return {};
    std::vector<cv::Point2d> in, out;
    in.reserve(raw.size());
    for (const auto& p : raw)
        in.emplace_back(p.x(), p.y());
    const cv::Matx33d k = toCv(cameraMatrix);
    cv::undistortPoints(
        in, out, k, coeffs(*this), cv::noArray(), k,
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-6));
    std::vector<Eigen::Vector2d> result;
    result.reserve(out.size());
    for (const auto& p : out)
        result.emplace_back(p.x, p.y);
    return result;
}

Eigen::Vector2d CameraIntrinsics::undistort(const Eigen::Vector2d& raw) const {
    return undistort(std::vector<Eigen::Vector2d>{raw}).front();
}

std::vector<Eigen::Vector2d>
CameraIntrinsics::distort(const std::vector<Eigen::Vector2d>& ideal) const {
    if (ideal.empty()) return {};
    const Eigen::Matrix3d kInv = cameraMatrix.inverse();
    std::vector<cv::Point3d> in;
    in.reserve(ideal.size());
    for (const auto& p : ideal) {
        const Eigen::Vector3d ray = kInv * p.homogeneous();
        in.emplace_back(ray.x() / ray.z(), ray.y() / ray.z(), 1.0);
    }
    std::vector<cv::Point2d> out;
    cv::projectPoints(in, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), toCv(cameraMatrix), coeffs(*this),
                      out);
    std::vector<Eigen::Vector2d> result;
    result.reserve(out.size());
    for (const auto& p : out)
        result.emplace_back(p.x, p.y);
    return result;
}

Eigen::Vector2d CameraIntrinsics::distort(const Eigen::Vector2d& ideal) const {
    return distort(std::vector<Eigen::Vector2d>{ideal}).front();
}

QJsonObject intrinsicsToJsonObject(const CameraIntrinsics& c) {
    QJsonArray k, d;
    for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col)
            k.append(c.cameraMatrix(r, col));
    for (const double x : c.distCoeffs)
        d.append(x);
    return QJsonObject{{"camera_matrix", k},
                       {"dist_coeffs", d},
                       {"image_size", QJsonArray{c.imageWidth, c.imageHeight}},
                       {"rms_px", c.rmsPx},
                       {"views", c.views}};
}

QByteArray intrinsicsToJson(const CameraIntrinsics& c) {
    return QJsonDocument(intrinsicsToJsonObject(c)).toJson(QJsonDocument::Indented);
}

CameraIntrinsics intrinsicsFromJsonObject(const QJsonObject& o, const std::string& where) {
    CameraIntrinsics c;
    const QJsonArray k = lensArray(o["camera_matrix"], where + "camera_matrix", 9);
    for (int i = 0; i < 9; ++i)
        c.cameraMatrix(i / 3, i % 3) =
            lensNumber(k[i], where + "camera_matrix[" + std::to_string(i) + "]");
    const Eigen::Matrix3d& m = c.cameraMatrix;
    if (!(m(0, 0) >= 1 && m(1, 1) >= 1) || m(0, 0) > 1e6 || m(1, 1) > 1e6)
        throw JsonFieldError(where + "camera_matrix: fx and fy (elements 0 and 4) must be in [1, "
                                     "1e6] pixels");
    if (m(1, 0) != 0 || m(2, 0) != 0 || m(2, 1) != 0 || m(2, 2) != 1)
        throw JsonFieldError(where + "camera_matrix must be [fx s cx, 0 fy cy, 0 0 1]");
    if (std::abs(m(0, 1)) > 1e6 || std::abs(m(0, 2)) > 1e6 || std::abs(m(1, 2)) > 1e6)
        throw JsonFieldError(where + "camera_matrix: skew and principal point must be within 1e6");
    const QJsonArray d = lensArray(o["dist_coeffs"], where + "dist_coeffs", 5);
    for (int i = 0; i < 5; ++i) {
        c.distCoeffs[static_cast<std::size_t>(i)] =
            lensNumber(d[i], where + "dist_coeffs[" + std::to_string(i) + "]");
        if (std::abs(c.distCoeffs[static_cast<std::size_t>(i)]) > 1000)
            throw JsonFieldError(where + "dist_coeffs[" + std::to_string(i) +
                                 "] is outside [-1000, 1000]");
    }
    const QJsonArray size = lensArray(o["image_size"], where + "image_size", 2);
    const double w = lensNumber(size[0], where + "image_size[0]");
    const double h = lensNumber(size[1], where + "image_size[1]");
    if (w < 1 || h < 1 || w != std::floor(w) || h != std::floor(h) || w > 1e5 || h > 1e5)
        throw JsonFieldError(where + "image_size must hold two positive whole numbers (pixels)");
    c.imageWidth = static_cast<int>(w);
    c.imageHeight = static_cast<int>(h);
    if (o.contains("rms_px")) {
        c.rmsPx = lensNumber(o["rms_px"], where + "rms_px");
        if (c.rmsPx < 0) throw JsonFieldError(where + "rms_px must not be negative");
    }
    if (o.contains("views")) {
        const double v = lensNumber(o["views"], where + "views");
        if (v < 0 || v > 1e6 || v != std::floor(v))
            throw JsonFieldError(where + "views must be a whole number 0..1000000");
        c.views = static_cast<int>(v);
    }
    return c;
}

IntrinsicsLoad intrinsicsFromJson(const QByteArray& json, const std::string& source) {
    IntrinsicsLoad out;
    const JsonObjectParse parse = parseJsonObject(json, source);
    if (!parse.object) {
        out.error = parse.error;
        return out;
    }
    try {
        out.intrinsics = intrinsicsFromJsonObject(*parse.object, "");
    } catch (const JsonFieldError& e) {
        out.error = source + ": " + e.what();
    }
    return out;
}

IntrinsicsLoad loadIntrinsicsFile(const QString& path) {
    const TextFile file = readTextFile(path);
    if (!file.error.empty()) return {std::nullopt, file.error};
    return intrinsicsFromJson(QByteArray::fromStdString(file.text), path.toStdString());
}

std::string saveIntrinsicsFile(const CameraIntrinsics& c, const QString& path) {
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly))
        return path.toStdString() + ": cannot write: " + file.errorString().toStdString();
    file.write(intrinsicsToJson(c));
    if (!file.commit())
        return path.toStdString() + ": cannot write: " + file.errorString().toStdString();
    return {};
}

} // namespace coopdyna
