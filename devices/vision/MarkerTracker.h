// Finds each robot's marker (two-colour disc, paper section 3.3, or ArUco fiducial) in a frame and
// maps it to a ground pose.
#pragma once

#include "geometry/GroundPose.h"
#include "geometry/PlaneHomography.h"
#include "vision/CameraGroundMap.h"
#include "vision/RobotMarkerConfig.h"

#include <Eigen/Dense>
#include <map>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace cv::aruco {
class Dictionary;
struct DetectorParameters;
} // namespace cv::aruco

namespace coopdyna {

struct TrackerOptions {
    // Colour classes in HSV. Brightness changes scale V and barely move H or S, so the hue band and
    // a saturation floor carry the identity; the value floor only rejects black cells and shadows.
    double hueToleranceDeg = 14;
    double minSaturation = 0.42;
    double minValue = 0.3; // above dark cells plus noise (their hue is random, their S high)
    // Local search: a square of this many body diameters (half side) around the predicted position.
    double searchRadiusBodies = 1.2;
    // A blob counts as the marker if its pixel area is within these fractions of the expected area
    // (from the marker's size on the floor and the homography's local scale).
    double minAreaFraction = 0.6;
    double maxAreaFraction = 1.5;
};

struct RobotObservation {
    int id = 0;
    std::string name;
    bool found = false;
    GroundPose pose;                  // valid when found
    Eigen::Vector2d imageBody{0, 0};  // pixel centroid of the whole disc (body + front pixels);
                                      // ArUco: the mean of the marker's corners
    Eigen::Vector2d imageFront{0, 0}; // pixel centroid of the front dot; ArUco: the midpoint of
                                      // the marker's right edge (corners 1, 2)
};

class MarkerTracker {
public:
    // Throws std::invalid_argument when two body hues, or a body and a front hue, are closer than
    // twice the hue tolerance: their colour classes would overlap and identities could swap.
    // `imageToGround` maps raw camera pixels to the floor: a homography, or a homography after the
    // lens undistortion (Calibration::groundMap()); only found points are undistorted, never the
    // image. ArUco markers (config.usesAruco()) need no colour checks.
    MarkerTracker(RobotMarkerConfig config, CameraGroundMap imageToGround,
                  TrackerOptions options = {});
    ~MarkerTracker();
    MarkerTracker(MarkerTracker&&) noexcept;
    MarkerTracker& operator=(MarkerTracker&&) noexcept;

    // One observation per configured robot, in the configuration's order.
    std::vector<RobotObservation> track(const cv::Mat& bgr, double timeSeconds);

    // Forget every track: the next frame searches the whole image for everyone.
    void reset();

    const RobotMarkerConfig& config() const { return config_; }
    long long wholeFrameSearches() const { return wholeFrameSearches_; }
    long long localSearches() const { return localSearches_; }

private:
    struct Track {
        bool found = false;
        Eigen::Vector2d pixel{0, 0};
        Eigen::Vector2d velocity{0, 0}; // pixels per second
        double time = 0;
    };
    struct Detection {
        Eigen::Vector2d body;
        Eigen::Vector2d front;
        double rank = 0; // lower is better: distance to the prediction, or minus the area
    };
    struct ColourBand {
        int hueLo = 0, hueHi = 0; // OpenCV hue units (0..179); lo > hi wraps through red
    };

    std::optional<Detection> detect(const cv::Mat& hsv, const cv::Point& offset,
                                    const cv::Size& frameSize, std::size_t robot,
                                    const std::optional<Eigen::Vector2d>& near) const;
    std::optional<Detection> searchWholeFrame(const cv::Mat& hsv,
                                              const std::vector<cv::Rect>& regions,
                                              std::size_t robot,
                                              const std::optional<Eigen::Vector2d>& near) const;
    std::vector<cv::Rect> colourfulRegions(const cv::Mat& hsv) const;
    cv::Mat mask(const cv::Mat& hsv, const ColourBand& band) const;
    double groundAreaPerPixel(const Eigen::Vector2d& pixel) const;
    std::vector<RobotObservation> trackAruco(const cv::Mat& bgr, double timeSeconds);

    RobotMarkerConfig config_;
    CameraGroundMap h_;
    // ArUco: the dictionary, detector settings, marker ID -> robot index.
    cv::Ptr<cv::aruco::Dictionary> dictionary_;
    cv::Ptr<cv::aruco::DetectorParameters> arucoParameters_; // whole frame: OpenCV's defaults
    cv::Ptr<cv::aruco::DetectorParameters> localParameters_; // one threshold window, per marker
    std::map<int, std::size_t> robotOfMarker_;
    std::vector<double> arucoSizePx_; // per robot: the marker's side in pixels when last found
    TrackerOptions options_;
    std::vector<ColourBand> bodyBands_, frontBands_;
    std::vector<Track> tracks_;
    long long wholeFrameSearches_ = 0;
    long long localSearches_ = 0;
};

} // namespace coopdyna
