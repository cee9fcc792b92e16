// Inputs the fuzz targets found, kept as unit tests so a default build checks them too.
#include "vision/CalibrationFile.h"

#include <gtest/gtest.h>

using namespace coopdyna;

// fuzz_calibration_json: an all-zero H passed the relative determinant test (0 < 0 is false), and
// a tiny-scaled H had a determinant that underflowed; both loaded with a non-finite inverse.
TEST(FuzzRegression, CalibrationWithAZeroOrUnderflowingHIsRefused) {
    for (const char* h :
         {"[[0,0,0],[0,0,0],[0,0,0]]", "[[1e-200,0,0],[0,1e-200,0],[0,0,1e-200]]"}) {
        const QByteArray json =
            QByteArray(R"({"H": )") + h + R"(, "image_size": [0, 0], "points": [], "rms_px": 0})";
        const CalibrationLoad load = calibrationFromJson(json, "cal.json");
        EXPECT_FALSE(load.calibration) << h;
        EXPECT_EQ(load.error.rfind("cal.json: H is singular", 0), 0u) << load.error;
    }
    const CalibrationLoad fine = calibrationFromJson(
        R"({"H": [[0.002,0,0],[0,0.002,0],[0,0,1]], "image_size": [0, 0], "points": [], "rms_px": 0})",
        "ok");
    ASSERT_TRUE(fine.calibration) << fine.error;
    EXPECT_TRUE(fine.calibration->homography.groundToImage().allFinite());
}
