# Tests of the devices layer; each area has its own executable.
# Vision: calibration on real photos, capture of a real video file, tracking on simulated frames.
add_executable(vision_tests
  vision/VisionTestMain.cpp
  vision/CalibrationTest.cpp
  vision/TrackerTest.cpp
  vision/VisionCliTest.cpp
  vision/CaptureTest.cpp
  vision/LensTest.cpp
  vision/ArucoTest.cpp
)
target_link_libraries(vision_tests PRIVATE coopdyna_vision coopdyna_test_support Qt6::Test GTest::gtest)
target_compile_definitions(vision_tests PRIVATE
  COOPDYNA_OPENCV_DATA="/usr/share/doc/opencv-doc/examples/data"
  COOPDYNA_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources"
  COOPDYNA_CLI="$<TARGET_FILE:coopdyna-cli>")
add_dependencies(vision_tests coopdyna-cli)
gtest_discover_tests(vision_tests DISCOVERY_TIMEOUT 60)
add_subdirectory(radio)
add_subdirectory(rig)
