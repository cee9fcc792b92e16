// Lens calibration and undistortion: chessboard intrinsics against OpenCV's own pipeline on real
// photos, the intrinsics file, calibration files with and without a lens, a simulated wide-angle
// lens recovered from rendered chessboards, and tracking through it.
#include "files/MazeFile.h"
#include "vision/CalibrationFile.h"
#include "vision/CameraGroundMap.h"
#include "vision/CameraIntrinsics.h"
#include "vision/LensCalibration.h"
#include "vision/MarkerTracker.h"
#include "vision/SimulatedCamera.h"

#include <QFile>
#include <QTemporaryDir>
#include <cmath>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace coopdyna {
namespace {

std::vector<std::string> docChessboards() {
    std::vector<std::string> out;
    for (int i = 1; i <= 14; ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "/left%02d.jpg", i);
        const std::string path = std::string(COOPDYNA_OPENCV_DATA) + name;
        if (QFile::exists(QString::fromStdString(path))) out.push_back(path); // left10 is absent
    }
    return out;
}

// OpenCV's own pipeline written out here (findChessboardCorners, cornerSubPix, calibrateCamera):
// the reference calibrate-camera must match. OpenCV's calibration sample refines with a half
// window of 11 (a 23 x 23 window), wider than these photos' ~25 px squares, so its corners are
// pulled by the neighbouring squares; findChessboard picks a half window that stays inside one
// square (5 here). Ours must match calibrateCamera on the same refinement and be no worse than the
// sample's.
TEST(LensCalibration, MatchesOpenCvsOwnCalibrationOnTheDocChessboards) {
    const std::vector<std::string> files = docChessboards();
    ASSERT_GE(files.size(), 10u);
    const cv::Size pattern(9, 6);
    struct Reference {
        cv::Size halfWindow;
        std::vector<std::vector<cv::Point2f>> views;
        cv::Mat k, d;
        double rms = 0;
    };
    std::vector<Reference> refs{{cv::Size(5, 5), {}, {}, {}, 0}, {cv::Size(11, 11), {}, {}, {}, 0}};
    std::vector<std::vector<cv::Point2f>> ours;
    cv::Size size;
    for (const auto& f : files) {
        const cv::Mat grey = cv::imread(f, cv::IMREAD_GRAYSCALE);
        ASSERT_FALSE(grey.empty()) << f;
        size = grey.size();
        for (Reference& ref : refs) {
            std::vector<cv::Point2f> corners;
            if (!cv::findChessboardCorners(grey, pattern, corners)) continue;
            cv::cornerSubPix(
                grey, corners, ref.halfWindow, cv::Size(-1, -1),
                cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
            ref.views.push_back(corners);
        }
        if (auto c = findChessboard(grey, ChessboardSpec{9, 6, 0.025})) ours.push_back(*c);
    }
    std::vector<cv::Point3f> board;
    for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 9; ++c)
            board.emplace_back(c * 0.025f, r * 0.025f, 0.f);
    for (Reference& ref : refs) {
        ASSERT_GE(ref.views.size(), 10u);
        std::vector<cv::Mat> rv, tv;
        ref.rms =
            cv::calibrateCamera(std::vector<std::vector<cv::Point3f>>(ref.views.size(), board),
                                ref.views, size, ref.k, ref.d, rv, tv);
    }
    EXPECT_EQ(ours.size(), refs[0].views.size());
    const LensCalibration fit = calibrateLens(ours, ChessboardSpec{9, 6, 0.025}, size);
    const CameraIntrinsics& c = fit.intrinsics;
    std::printf("[ numbers  ] ours: rms %.4f px fx %.2f fy %.2f k1 %.4f (%zu views); "
                "calibrateCamera, same corners: rms %.4f fx %.2f k1 %.4f; OpenCV sample "
                "(half window 11): rms %.4f fx %.2f k1 %.4f\n",
                c.rmsPx, c.fx(), c.fy(), c.distCoeffs[0], ours.size(), refs[0].rms,
                refs[0].k.at<double>(0, 0), refs[0].d.at<double>(0), refs[1].rms,
                refs[1].k.at<double>(0, 0), refs[1].d.at<double>(0));
    const Reference& same = refs[0];
    EXPECT_NEAR(c.rmsPx, same.rms, 0.1 * same.rms);
    EXPECT_NEAR(c.fx(), same.k.at<double>(0, 0), 0.02 * same.k.at<double>(0, 0));
    EXPECT_NEAR(c.fy(), same.k.at<double>(1, 1), 0.02 * same.k.at<double>(1, 1));
    EXPECT_NEAR(c.cameraMatrix(0, 2), same.k.at<double>(0, 2), 5.0);
    EXPECT_NEAR(c.distCoeffs[0], same.d.at<double>(0), 0.05);
    const Reference& sample = refs[1];
    EXPECT_NEAR(c.fx(), sample.k.at<double>(0, 0), 0.02 * sample.k.at<double>(0, 0));
    EXPECT_LE(c.rmsPx, sample.rms * 1.1);
    EXPECT_EQ(c.imageWidth, 640);
    EXPECT_EQ(c.imageHeight, 480);
    EXPECT_EQ(c.views, static_cast<int>(ours.size()));
    ASSERT_EQ(fit.viewRmsPx.size(), ours.size());
    for (const double v : fit.viewRmsPx)
        EXPECT_LT(v, 1.0);    // these photos fit to a fraction of a pixel
    EXPECT_GT(c.rmsPx, 0.01); // a real fit, not an exact one
}

TEST(LensCalibration, RefusesTooFewViews) {
    const std::vector<std::string> files = docChessboards();
    ASSERT_GE(files.size(), 2u);
    std::vector<std::vector<cv::Point2f>> views;
    for (std::size_t i = 0; i < 2; ++i)
        views.push_back(*findChessboard(cv::imread(files[i]), ChessboardSpec{9, 6, 0.025}));
    try {
        calibrateLens(views, ChessboardSpec{9, 6, 0.025}, cv::Size(640, 480));
        FAIL() << "two views were accepted";
    } catch (const LensCalibrationError& e) {
        EXPECT_STREQ(e.what(), "need at least 3 views with the whole board, got 2");
    }
    // A photo without that board is no view.
    EXPECT_FALSE(findChessboard(cv::imread(std::string(COOPDYNA_OPENCV_DATA) + "/HappyFish.jpg"),
                                ChessboardSpec{9, 6, 0.025}));
    EXPECT_FALSE(findChessboard(cv::imread(files[0]), ChessboardSpec{7, 5, 0.025}));
}

CameraIntrinsics wideAngle() {
    CameraIntrinsics c;
    c.cameraMatrix << 900, 0, 639.5, 0, 900, 359.5, 0, 0, 1;
    c.distCoeffs = {-0.2, 0.03, 0, 0, 0};
    c.imageWidth = 1280;
    c.imageHeight = 720;
    return c;
}

TEST(CameraIntrinsics, UndistortInvertsTheLensEvenInTheCorners) {
    const CameraIntrinsics c = wideAngle();
    for (const Eigen::Vector2d& ideal : {Eigen::Vector2d(639.5, 359.5), Eigen::Vector2d(100, 80),
                                         Eigen::Vector2d(1200, 700), Eigen::Vector2d(-40, 760)}) {
        const Eigen::Vector2d raw = c.distort(ideal);
        EXPECT_LT((c.undistort(raw) - ideal).norm(), 1e-3) << ideal.transpose();
    }
    // Barrel distortion pulls the corners in by tens of pixels.
    EXPECT_GT((c.distort({0, 0}) - Eigen::Vector2d(0, 0)).norm(), 40);
    EXPECT_LT((c.distort({639.5, 359.5}) - Eigen::Vector2d(639.5, 359.5)).norm(), 1e-9);
}

// A camera 1.6 m above the floor looking down, slightly tilted, with a k1 = -0.2 lens: its floor ->
// ideal-pixel homography is K [r1 r2 t], and cv::projectPoints of the floor points in 3-D is the
// independent reference for where the lens puts them.
struct TiltedWideAngle {
    CameraIntrinsics lens;
    cv::Vec3d rvec{3.1, 0.05, 0.0};
    cv::Vec3d tvec{-1.0, 0.6, 1.6};
    CameraGroundMap map() const {
        cv::Matx33d r;
        cv::Rodrigues(rvec, r);
        Eigen::Matrix3d groundToIdeal;
        for (int i = 0; i < 3; ++i)
            groundToIdeal.row(i) << r(i, 0), r(i, 1), tvec[i];
        groundToIdeal = lens.cameraMatrix * groundToIdeal;
        return CameraGroundMap(PlaneHomography(groundToIdeal.inverse()), lens);
    }
    Eigen::Vector2d project(const Eigen::Vector2d& ground) const {
        cv::Matx33d k;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                k(i, j) = lens.cameraMatrix(i, j);
        std::vector<cv::Point2d> out;
        cv::projectPoints(std::vector<cv::Point3d>{{ground.x(), ground.y(), 0}}, rvec, tvec, k,
                          std::vector<double>(lens.distCoeffs.begin(), lens.distCoeffs.end()), out);
        return {out[0].x, out[0].y};
    }
};

TEST(CameraGroundMap, FloorToImageBendsThroughTheLensAndRoundTripsInTheCorners) {
    TiltedWideAngle cam;
    cam.lens = wideAngle();
    cam.lens.distCoeffs = {-0.2, 0, 0, 0, 0};
    const CameraGroundMap map = cam.map();
    // The floor points the camera sees in its four image corners (and the centre).
    for (const Eigen::Vector2d& corner :
         {Eigen::Vector2d(0, 0), Eigen::Vector2d(1279, 0), Eigen::Vector2d(1279, 719),
          Eigen::Vector2d(0, 719), Eigen::Vector2d(640, 360)}) {
        const auto ground = map.toGround(corner);
        ASSERT_TRUE(ground) << corner.transpose();
        const auto image = map.toImage(*ground);
        ASSERT_TRUE(image);
        // Where a real camera of that pose and lens sees the floor point.
        EXPECT_LT((*image - cam.project(*ground)).norm(), 1e-6) << corner.transpose();
        EXPECT_LT((*image - corner).norm(), 0.01) << corner.transpose();
        const auto back = map.toGround(*image);
        ASSERT_TRUE(back);
        EXPECT_LT((*back - *ground).norm(), 1e-3) << corner.transpose(); // 1 mm
    }
    // The lens matters there: the homography alone is tens of pixels off in the corners.
    const Eigen::Vector2d cornerGround = *map.toGround(Eigen::Vector2d(0, 0));
    EXPECT_GT((*map.homography().toImage(cornerGround) - Eigen::Vector2d(0, 0)).norm(), 40);
    // Many floor points at once give the same as one by one, and as the 3-D projection.
    std::vector<Eigen::Vector2d> grid;
    for (double x = 0; x <= 2.0; x += 0.25)
        for (double y = 0; y <= 1.2; y += 0.2)
            grid.emplace_back(x, y);
    const auto batch = map.toImage(grid);
    ASSERT_EQ(batch.size(), grid.size());
    for (std::size_t i = 0; i < grid.size(); ++i) {
        ASSERT_TRUE(batch[i]);
        EXPECT_LT((*batch[i] - cam.project(grid[i])).norm(), 1e-6) << grid[i].transpose();
        EXPECT_EQ(*batch[i], *map.toImage(grid[i]));
    }
}

TEST(CameraGroundMap, WithoutALensFloorToImageIsThePlainHomography) {
    TiltedWideAngle cam;
    cam.lens = wideAngle();
    const CameraGroundMap withLens = cam.map();
    const CameraGroundMap plain(withLens.homography());
    CameraIntrinsics straight = cam.lens;
    straight.distCoeffs = {0, 0, 0, 0, 0};
    const CameraGroundMap straightLens(withLens.homography(), straight);
    for (const Eigen::Vector2d& g : {Eigen::Vector2d(0, 0), Eigen::Vector2d(2.0, 1.2),
                                     Eigen::Vector2d(0.3, 1.1), Eigen::Vector2d(1, 0.6)}) {
        const auto h = withLens.homography().toImage(g);
        ASSERT_TRUE(h);
        EXPECT_EQ(*plain.toImage(g), *h);
        EXPECT_LT((*straightLens.toImage(g) - *h).norm(), 1e-9);
    }
}

TEST(CameraIntrinsics, FileRoundTripsAndBadFieldsAreNamed) {
    QTemporaryDir dir;
    const QString path = dir.filePath("camera.json");
    CameraIntrinsics c = wideAngle();
    c.rmsPx = 0.21;
    c.views = 12;
    ASSERT_EQ(saveIntrinsicsFile(c, path), "");
    const IntrinsicsLoad load = loadIntrinsicsFile(path);
    ASSERT_TRUE(load.intrinsics) << load.error;
    EXPECT_EQ(load.intrinsics->cameraMatrix, c.cameraMatrix);
    EXPECT_EQ(load.intrinsics->distCoeffs, c.distCoeffs);
    EXPECT_EQ(load.intrinsics->imageWidth, 1280);
    EXPECT_EQ(load.intrinsics->views, 12);
    const auto error = [](const char* json) { return intrinsicsFromJson(json, "cam.json").error; };
    const std::string good = R"("dist_coeffs":[0,0,0,0,0],"image_size":[640,480])";
    EXPECT_EQ(error(("{\"camera_matrix\":[500,0,320,0,500,240,0,0,1]," + good + "}").c_str()), "");
    EXPECT_EQ(error(("{\"camera_matrix\":[500,0,320,0,500,240,0,0]," + good + "}").c_str()),
              "cam.json: camera_matrix must have 9 elements, not 8");
    EXPECT_EQ(error(("{\"camera_matrix\":[-5,0,320,0,500,240,0,0,1]," + good + "}").c_str()),
              "cam.json: camera_matrix: fx and fy (elements 0 and 4) must be in [1, 1e6] pixels");
    EXPECT_EQ(error(("{\"camera_matrix\":[500,0,320,0,500,240,0,0,\"x\"]," + good + "}").c_str()),
              "cam.json: camera_matrix[8] must be a number");
    EXPECT_EQ(error(R"({"camera_matrix":[500,0,320,0,500,240,0,0,1],"dist_coeffs":[0,0,0,0],
                        "image_size":[640,480]})"),
              "cam.json: dist_coeffs must have 5 elements, not 4");
    EXPECT_EQ(error(R"({"camera_matrix":[500,0,320,0,500,240,0,0,1],"dist_coeffs":[0,0,0,0,0],
                        "image_size":[0,480]})"),
              "cam.json: image_size must hold two positive whole numbers (pixels)");
    EXPECT_EQ(error("{\"camera_matrix\": 3").rfind("cam.json:1:", 0), 0u); // syntax: LINE:COL
}

std::vector<PointPair> cornerClicks(const CameraGroundMap& truth, const Maze& maze) {
    // The operator clicks the four outer corners and the middle of each edge and the centre:
    // exactly, so that only the lens model makes a difference.
    std::vector<PointPair> out;
    const double w = maze.cols() * maze.cellSide(), h = maze.rows() * maze.cellSide();
    for (const auto& [x, y] : std::vector<std::pair<double, double>>{
             {0, 0}, {w, 0}, {w, h}, {0, h}, {w / 2, 0}, {w, h / 2}, {w / 2, h}, {0, h / 2}})
        out.push_back({*truth.toImage({x, y}), {x, y}});
    return out;
}

TEST(Calibration, WithALensUndistortsTheClicksAndRoundTripsThroughJson) {
    const Maze maze(6, 9, 0.25);
    const CameraIntrinsics lens = wideAngle();
    const PlaneHomography h(overheadGroundToImage(maze, 1280, 720).inverse());
    const CameraGroundMap truth(h, lens);
    const auto clicks = cornerClicks(truth, maze);
    const Calibration withLens = fitCalibration(clicks, {}, 1280, 720, lens);
    const Calibration without = fitCalibration(clicks, {}, 1280, 720);
    EXPECT_LT(withLens.rmsPx, 0.01);
    EXPECT_GT(without.rmsPx, 2.0); // a homography cannot bend straight lines
    // A point the clicks did not touch: inside cell (1, 1), off the clicked lines.
    const Eigen::Vector2d g(0.37, 0.31);
    const Eigen::Vector2d raw = *truth.toImage(g);
    EXPECT_LT((*withLens.groundMap().toGround(raw) - g).norm(), 0.0005);
    EXPECT_GT((*without.groundMap().toGround(raw) - g).norm(), 0.01);

    const CalibrationLoad back = calibrationFromJson(calibrationToJson(withLens), "cal.json");
    ASSERT_TRUE(back.calibration) << back.error;
    ASSERT_TRUE(back.calibration->camera);
    EXPECT_EQ(back.calibration->camera->distCoeffs, lens.distCoeffs);
    EXPECT_LT((*back.calibration->groundMap().toGround(raw) - g).norm(), 0.0005);
    EXPECT_NEAR(back.calibration->residualsPx[2], withLens.residualsPx[2], 1e-6);

    EXPECT_EQ(calibrationFromJson(R"({"image_size":[0,0],"points":[],"rms_px":0,
                                      "H":[[1,0,0],[0,1,0],[0,0,1]],"camera":{"camera_matrix":[1]}})",
                                  "cal.json")
                  .error,
              "cal.json: camera.camera_matrix must have 9 elements, not 1");
}

TEST(Calibration, FilesWithoutALensStillLoadAndMapRawPixels) {
    // A calibration file as written before lens calibration existed.
    const CalibrationLoad old = calibrationFromJson(
        R"({"image_size":[1280,720],"points":[{"u":0,"v":0,"x":0,"y":0}],
            "H":[[0.002,0,0],[0,0.002,0],[0,0,1]],"residuals_px":[0],"rms_px":0.1})",
        "old.json");
    ASSERT_TRUE(old.calibration) << old.error;
    EXPECT_FALSE(old.calibration->camera);
    EXPECT_FALSE(calibrationToJson(*old.calibration).contains("camera"));
    const auto g = old.calibration->groundMap().toGround({500, 250});
    ASSERT_TRUE(g);
    EXPECT_NEAR(g->x(), 1.0, 1e-12);
    EXPECT_NEAR(g->y(), 0.5, 1e-12);
}

SimulatedCameraOptions lensCamera(double k1) {
    SimulatedCameraOptions o;
    o.noiseSigma = 4;
    o.lightingAmplitude = 0.2;
    o.lightingPeriodS = 4;
    o.lensK1 = k1;
    o.seed = 5;
    return o;
}

TEST(SimulatedLens, RenderedChessboardsRecoverTheLens) {
    const Maze maze(6, 9, 0.25);
    const SimulatedCamera camera(maze, defaultRobotMarkerConfig(), lensCamera(-0.2));
    ASSERT_TRUE(camera.lens());
    const ChessboardSpec board{9, 6, 0.04};
    std::vector<std::vector<cv::Point2f>> views;
    const auto poses = chessboardCalibrationPoses(board, 1280, 720, camera.lens()->fx(), 14);
    for (std::size_t i = 0; i < poses.size(); ++i) {
        const cv::Mat image =
            camera.renderChessboard(board, poses[i].first, poses[i].second, 0.3 * double(i));
        if (auto c = findChessboard(image, board)) views.push_back(*c);
    }
    ASSERT_GE(views.size(), 10u);
    const CameraIntrinsics fit = calibrateLens(views, board, cv::Size(1280, 720)).intrinsics;
    const double f = camera.lens()->fx();
    EXPECT_NEAR(fit.fx(), f, 0.03 * f);
    EXPECT_NEAR(fit.fy(), f, 0.03 * f);
    EXPECT_NEAR(fit.distCoeffs[0], -0.2, 0.04);
    EXPECT_LT(fit.rmsPx, 0.5);
}

// Colour markers through the lens: with the lens model the clicked calibration places the robots
// to millimetres; the homography alone leaves centimetres at the edges.
TEST(SimulatedLens, ColourMarkersAreAccurateOnceTheLensIsCalibrated) {
    const Maze maze(6, 9, 0.25);
    const SimulatedCamera camera(maze, defaultRobotMarkerConfig(), lensCamera(-0.2));
    const auto clicks = cornerClicks(camera.groundMap(), maze);
    const Calibration withLens = fitCalibration(clicks, {}, 1280, 720, camera.lens());
    const Calibration without = fitCalibration(clicks, {}, 1280, 720);
    MarkerTracker lensTracker(camera.markers(), withLens.groundMap());
    MarkerTracker plainTracker(camera.markers(), without.groundMap());
    double sumLens = 0, sumPlain = 0;
    int n = 0;
    // Robot 1 sweeps the arena including its corner cells; robot 2 stays mid-arena.
    for (int k = 0; k < 54; ++k) {
        const double x = 0.125 + 0.25 * (k % 9), y = 0.125 + 0.25 * (k / 9);
        const std::vector<GroundPose> truth{{x, y, 0.3 * k}, {1.1, 0.7, 0}};
        const cv::Mat frame = camera.render(truth, k / 30.0);
        const auto a = lensTracker.track(frame, k / 30.0);
        const auto b = plainTracker.track(frame, k / 30.0);
        ASSERT_TRUE(a[0].found) << k;
        ASSERT_TRUE(b[0].found) << k;
        sumLens += std::pow(std::hypot(a[0].pose.x - x, a[0].pose.y - y), 2);
        sumPlain += std::pow(std::hypot(b[0].pose.x - x, b[0].pose.y - y), 2);
        ++n;
    }
    EXPECT_LT(std::sqrt(sumLens / n), 0.005);
    EXPECT_GT(std::sqrt(sumPlain / n), 0.01);
}

} // namespace
} // namespace coopdyna
