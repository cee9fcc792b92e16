// Calibration: the homography fit on real chessboard photos, degenerate input, the points format,
// JSON.
#include "vision/CalibrationFile.h"
#include "vision/CalibrationPointsFormat.h"
#include "vision/HomographyCalibration.h"

#include <QFile>
#include <QTemporaryDir>
#include <cmath>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace coopdyna {
namespace {

constexpr int kBoardCols = 9; // inner corners per row
constexpr int kBoardRows = 6;
constexpr double kSquare = 0.025; // metres: the board plays the floor

// Corners of one of opencv-doc's chessboard photos, paired with board coordinates (row-major, as
// cv::findChessboardCorners orders them). With `undistort`, the lens distortion is removed with the
// intrinsics opencv-doc ships for these very photos (left_intrinsics.yml): then the board is an
// exact plane-to-plane map and eq. (2) must fit to sub-pixel accuracy.
std::vector<PointPair> boardPairs(const std::string& file, bool undistort = false) {
    const std::string data = COOPDYNA_OPENCV_DATA;
    const cv::Mat image = cv::imread(data + "/" + file, cv::IMREAD_GRAYSCALE);
    if (image.empty()) return {};
    std::vector<cv::Point2f> corners;
    if (!cv::findChessboardCorners(image, cv::Size(kBoardCols, kBoardRows), corners)) return {};
    cv::cornerSubPix(image, corners, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
    if (undistort) {
        cv::FileStorage fs(data + "/left_intrinsics.yml", cv::FileStorage::READ);
        cv::Mat k, d;
        fs["camera_matrix"] >> k;
        fs["distortion_coefficients"] >> d;
        if (k.empty() || d.empty()) return {};
        std::vector<cv::Point2f> flat;
        cv::undistortPoints(corners, flat, k, d, cv::noArray(), k);
        corners = flat;
    }
    std::vector<PointPair> out;
    for (int r = 0; r < kBoardRows; ++r)
        for (int c = 0; c < kBoardCols; ++c) {
            const cv::Point2f& p = corners[static_cast<std::size_t>(r * kBoardCols + c)];
            out.push_back({Eigen::Vector2d(p.x, p.y), Eigen::Vector2d(c * kSquare, r * kSquare)});
        }
    return out;
}

std::vector<PointPair> outerCorners(const std::vector<PointPair>& all) {
    const int last = kBoardCols - 1, bottom = (kBoardRows - 1) * kBoardCols;
    return {all[0], all[static_cast<std::size_t>(last)],
            all[static_cast<std::size_t>(bottom + last)], all[static_cast<std::size_t>(bottom)]};
}

class ChessboardPhoto : public ::testing::TestWithParam<const char*> {};

struct FourCornerPrediction {
    double rms = 0;
    double worst = 0;
};

// The operator's flow: only the four outer corners are clicked; how well does that map place
// every other corner?
FourCornerPrediction predictFromOuterCorners(const std::vector<PointPair>& pairs) {
    const Calibration four = fitCalibration(outerCorners(pairs));
    EXPECT_LT(four.rmsPx, 1e-3); // four points determine a homography exactly
    FourCornerPrediction out;
    double sum = 0;
    for (const auto& p : pairs) {
        const auto predicted = four.homography.toImage(p.ground);
        EXPECT_TRUE(predicted);
        if (!predicted) continue;
        const double e = (*predicted - p.image).norm();
        out.worst = std::max(out.worst, e);
        sum += e * e;
    }
    out.rms = std::sqrt(sum / static_cast<double>(pairs.size()));
    return out;
}

TEST_P(ChessboardPhoto, UndistortedCornersFitEquationTwoToSubPixelAccuracy) {
    // left02 is the view that opencv-doc's own calibration fits worst (1.18 px, against 0.16..0.38
    // for the others): its corners are not good enough to test sub-pixel claims with.
    if (std::string(GetParam()) == "left02.jpg")
        GTEST_SKIP() << "the shipped intrinsics do not fit this view";
    const auto pairs = boardPairs(GetParam(), true);
    ASSERT_EQ(pairs.size(), std::size_t(kBoardCols * kBoardRows))
        << "corners not found in " << GetParam();
    const Calibration all = fitCalibration(pairs, {}, 640, 480);
    EXPECT_LT(all.rmsPx, 0.6);
    ASSERT_EQ(all.residualsPx.size(), pairs.size());
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        EXPECT_LT(all.residualsPx[i], 3.0) << "corner " << i;
        const auto ground = all.homography.toGround(pairs[i].image);
        ASSERT_TRUE(ground);
        EXPECT_LT((*ground - pairs[i].ground).norm(), 0.15 * kSquare) << "corner " << i; // ~3 px
    }
    const FourCornerPrediction p = predictFromOuterCorners(pairs);
    EXPECT_LT(p.rms, 1.0);
    EXPECT_LT(p.worst, 3.5);
}

TEST_P(ChessboardPhoto, RawPhotosFitWithinTheLensDistortion) {
    // Straight from the webcam: the uncorrected barrel distortion (k1 = -0.27) bends the board's
    // lines by a few pixels, which the residuals must show, and no more than that.
    const auto raw = boardPairs(GetParam());
    const auto flat = boardPairs(GetParam(), true);
    ASSERT_FALSE(raw.empty());
    ASSERT_FALSE(flat.empty());
    const Calibration rawFit = fitCalibration(raw), flatFit = fitCalibration(flat);
    EXPECT_GT(rawFit.rmsPx, flatFit.rmsPx);
    EXPECT_LT(rawFit.rmsPx, 2.5);
    const FourCornerPrediction p = predictFromOuterCorners(raw);
    EXPECT_LT(p.rms, 5.0);
    EXPECT_LT(p.worst, 8.0);
}

INSTANTIATE_TEST_SUITE_P(OpenCvSamples, ChessboardPhoto,
                         ::testing::Values("left01.jpg", "left02.jpg", "left03.jpg", "left04.jpg",
                                           "left05.jpg", "left06.jpg", "left07.jpg", "left08.jpg",
                                           "left09.jpg", "left11.jpg", "left12.jpg", "left13.jpg",
                                           "left14.jpg"));

TEST(HomographyCalibration, RansacRejectsGrossOutliersThatSpoilLeastSquares) {
    auto pairs = boardPairs("left01.jpg", true);
    ASSERT_FALSE(pairs.empty());
    const std::vector<std::size_t> spoiled{3, 17, 30, 44};
    for (const std::size_t i : spoiled)
        pairs[i].image += Eigen::Vector2d(35, -28); // mis-clicks
    const Calibration plain = fitCalibration(pairs);
    CalibrationOptions ransac;
    ransac.method = FitMethod::Ransac;
    ransac.ransacThresholdPx = 3;
    const Calibration robust = fitCalibration(pairs, ransac);
    EXPECT_GT(plain.rmsPx, 5.0);
    EXPECT_LT(robust.rmsPx, 1.5);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
        const bool isSpoiled = std::find(spoiled.begin(), spoiled.end(), i) != spoiled.end();
        EXPECT_EQ(robust.inliers[i], !isSpoiled) << "point " << i;
        if (isSpoiled) {
            EXPECT_GT(robust.residualsPx[i], 30.0);
        }
    }
}

std::vector<PointPair> square() {
    return {
        {{100, 100}, {0, 0}}, {{500, 110}, {2, 0}}, {{520, 400}, {2, 1.5}}, {{90, 390}, {0, 1.5}}};
}

std::string refusal(const std::vector<PointPair>& pairs) {
    try {
        fitCalibration(pairs);
    } catch (const CalibrationError& e) {
        return e.what();
    }
    return "(accepted)";
}

TEST(HomographyCalibration, RefusesDegenerateInputNamingTheProblem) {
    auto three = square();
    three.pop_back();
    EXPECT_EQ(refusal(three), "need at least 4 point pairs, got 3");

    auto collinear = square();
    collinear[2].image = {300, 105}; // on the line through image points 1 and 2
    EXPECT_NE(refusal(collinear).find("image points 1, 2 and 3 are collinear"), std::string::npos)
        << refusal(collinear);

    auto collinearGround = square();
    collinearGround[3].ground = {1, 0};
    EXPECT_NE(refusal(collinearGround).find("ground points"), std::string::npos)
        << refusal(collinearGround);
    EXPECT_NE(refusal(collinearGround).find("collinear"), std::string::npos);

    auto duplicate = square();
    duplicate[3].image = duplicate[1].image;
    EXPECT_EQ(refusal(duplicate), "point 2 and point 4 have the same image point");

    auto notFinite = square();
    notFinite[2].ground.x() = std::nan("");
    EXPECT_EQ(refusal(notFinite), "point 3 has a non-finite coordinate");

    // Clicking corners 3 and 4 in swapped order: a "bow tie" that only a folded floor could show.
    auto folded = square();
    std::swap(folded[2].image, folded[3].image);
    EXPECT_NE(refusal(folded).find("folds the floor"), std::string::npos) << refusal(folded);

    // More than four points, all but one on a line: still no four in general position.
    std::vector<PointPair> nearPencil;
    for (int i = 0; i < 5; ++i)
        nearPencil.push_back({{100.0 + 80 * i, 100.0 + 20 * i}, {0.5 * i, 0}});
    nearPencil.push_back({{300, 400}, {1, 1}});
    EXPECT_NE(refusal(nearPencil).find("5 of 6 lie on one line"), std::string::npos)
        << refusal(nearPencil);

    EXPECT_EQ(refusal(square()), "(accepted)");
}

TEST(HomographyCalibration, MazeCornersFollowFromSizeAndCellSide) {
    const auto c = mazeOuterCornersGround(6, 8, 0.25);
    EXPECT_EQ(c[0], Eigen::Vector2d(0, 0));
    EXPECT_EQ(c[1], Eigen::Vector2d(2.0, 0));
    EXPECT_EQ(c[2], Eigen::Vector2d(2.0, 1.5));
    EXPECT_EQ(c[3], Eigen::Vector2d(0, 1.5));
}

TEST(CalibrationPointsFormat, ParsesPairsAndComments) {
    const auto pairs =
        parseCalibrationPoints("# u v x y\n  100 100 0 0  # corner (0,0)\n\n500.5 110 2 0\n"
                               "520 400 2 1.5\r\n90 390 0 1.5",
                               "p.txt");
    ASSERT_EQ(pairs.size(), 4u);
    EXPECT_EQ(pairs[1].image, Eigen::Vector2d(500.5, 110));
    EXPECT_EQ(pairs[3].ground, Eigen::Vector2d(0, 1.5));
}

TEST(CalibrationPointsFormat, ErrorsNameFileLineAndColumn) {
    const auto error = [](const char* text) {
        try {
            parseCalibrationPoints(text, "p.txt");
        } catch (const PointsFormatError& e) {
            return std::string(e.what());
        }
        return std::string("(accepted)");
    };
    EXPECT_EQ(error("1 2 3 4\n1 2 x 4\n"), "p.txt:2:5: x (metres): 'x' is not a number");
    EXPECT_EQ(error("1 2 3\n"), "p.txt:1:6: missing y (metres): each line is `u v x y`");
    EXPECT_EQ(error("1 2 3 4 5\n"), "p.txt:1:9: unexpected '5' after `u v x y`");
    EXPECT_EQ(error("1 nan 3 4\n"), "p.txt:1:3: v (pixels) is not finite");
}

TEST(CalibrationFile, SavesAndLoadsTheSameMatrix) {
    const Calibration c = fitCalibration(square(), {}, 640, 480);
    QTemporaryDir dir;
    const QString path = dir.filePath("calibration.json");
    ASSERT_EQ(saveCalibrationFile(c, path), "");
    const CalibrationLoad loaded = loadCalibrationFile(path);
    ASSERT_TRUE(loaded.calibration) << loaded.error;
    EXPECT_EQ(loaded.calibration->imageWidth, 640);
    EXPECT_EQ(loaded.calibration->imageHeight, 480);
    EXPECT_TRUE(loaded.calibration->homography.imageToGround().isApprox(
        c.homography.imageToGround(), 1e-12));
    ASSERT_EQ(loaded.calibration->pairs.size(), 4u);
    EXPECT_EQ(loaded.calibration->pairs[2].image, c.pairs[2].image);
    EXPECT_DOUBLE_EQ(loaded.calibration->rmsPx, c.rmsPx);

    QFile file(path);
    ASSERT_TRUE(file.open(QIODevice::ReadOnly));
    const QByteArray text = file.readAll();
    EXPECT_TRUE(text.contains("\"H\"")) << text.toStdString();
    EXPECT_TRUE(text.contains("\"rms_px\""));
    EXPECT_TRUE(text.contains("\"image_size\""));
}

TEST(CalibrationFile, ErrorsNameTheFileAndTheProblem) {
    const auto error = [](const char* json) { return calibrationFromJson(json, "c.json").error; };
    EXPECT_EQ(error(R"({"image_size":[1,1],"points":[],"rms_px":0})"),
              "c.json: H must be an array");
    EXPECT_EQ(error(R"({"image_size":[1,1],"points":[],"rms_px":0,"H":[[1,0,0],[0,1,0]]})"),
              "c.json: H must have 3 elements, not 2");
    EXPECT_EQ(
        error(R"({"image_size":[1,1],"points":[],"rms_px":0,"H":[[1,0,0],[0,1,0],[0,"a",1]]})"),
        "c.json: H[2][1] must be a number");
    EXPECT_EQ(error(R"({"image_size":[1,1],"points":[],"rms_px":0,"H":[[1,0,0],[2,0,0],[0,0,1]]})"),
              "c.json: H is singular");
    EXPECT_EQ(error("{"), "c.json:1:2: unterminated object");
    EXPECT_EQ(error("{\n  \"image_size\": [640, 480],\n  \"H\": [1, 2,, 3]\n}"),
              "c.json:3:15: illegal value"); // Qt points just past the bad token
    EXPECT_EQ(loadCalibrationFile("/nonexistent/c.json").error,
              "/nonexistent/c.json: no such file");
}

} // namespace
} // namespace coopdyna
