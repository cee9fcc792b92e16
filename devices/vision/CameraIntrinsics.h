// A camera's lens model (pinhole matrix and OpenCV's distortion k1 k2 p1 p2 k3): raw pixels to
// undistorted ones and back, and its JSON form.
#pragma once

#include <Eigen/Dense>
#include <QByteArray>
#include <QJsonObject>
#include <QString>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace coopdyna {

struct CameraIntrinsics {
    Eigen::Matrix3d cameraMatrix = Eigen::Matrix3d::Identity(); // fx 0 cx; 0 fy cy; 0 0 1
    std::array<double, 5> distCoeffs{};                         // k1 k2 p1 p2 k3
    int imageWidth = 0;
    int imageHeight = 0;
    double rmsPx = 0; // of the chessboard fit that found it (0: unknown)
    int views = 0;    // chessboard views used (0: unknown)

    double fx() const { return cameraMatrix(0, 0); }
    double fy() const { return cameraMatrix(1, 1); }

    // Raw (distorted) pixels -> ideal pixels of the same camera matrix (cv::undistortPoints with
    // P = K, iterated to convergence: the default 5 iterations leave pixels of error in the
    // corners of a wide-angle lens).
    Eigen::Vector2d undistort(const Eigen::Vector2d& raw) const;
    std::vector<Eigen::Vector2d> undistort(const std::vector<Eigen::Vector2d>& raw) const;
    // Ideal pixels -> raw pixels (cv::projectPoints of the normalised ray).
    Eigen::Vector2d distort(const Eigen::Vector2d& ideal) const;
    std::vector<Eigen::Vector2d> distort(const std::vector<Eigen::Vector2d>& ideal) const;
};

// {"camera_matrix": [9 numbers, row-major], "dist_coeffs": [k1, k2, p1, p2, k3],
//  "image_size": [w, h], "rms_px": r, "views": n}
QJsonObject intrinsicsToJsonObject(const CameraIntrinsics& c);
QByteArray intrinsicsToJson(const CameraIntrinsics& c);

// Reads and checks an intrinsics object; throws JsonFieldError naming the field (prefixed with
// `where`, e.g. "camera."): fx, fy in [1, 1e6], the matrix's last row 0 0 1 and a zero below the
// diagonal, finite coefficients within +-1000, image_size two positive whole numbers.
CameraIntrinsics intrinsicsFromJsonObject(const QJsonObject& o, const std::string& where);

struct IntrinsicsLoad {
    std::optional<CameraIntrinsics> intrinsics;
    std::string error; // `SOURCE: what is wrong`
};
IntrinsicsLoad intrinsicsFromJson(const QByteArray& json, const std::string& source);
IntrinsicsLoad loadIntrinsicsFile(const QString& path);
// Atomic write; returns an empty string on success, else the error naming the file.
std::string saveIntrinsicsFile(const CameraIntrinsics& c, const QString& path);

} // namespace coopdyna
