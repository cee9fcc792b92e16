# Qt + OpenCV I/O: files, capture, tracking, radio, the simulated rig. Workers run on their own threads.
add_library(coopdyna_devices STATIC
  files/TextFileReader.cpp
  files/MazeFile.cpp
)
target_include_directories(coopdyna_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopdyna_devices PUBLIC coopdyna_engine Qt6::Core)

# Vision: calibration (eq. 2), capture, the simulated camera and colour-marker tracking.
add_library(coopdyna_vision STATIC
  vision/HomographyCalibration.cpp
  vision/CalibrationPointsFormat.cpp
  vision/CalibrationFile.cpp
  vision/RobotMarkerConfig.cpp
  vision/SimulatedCamera.cpp
  vision/MarkerTracker.cpp
  vision/VideoSource.cpp
  vision/FrameSource.h
  vision/LatestFrameSlot.h
  vision/FrameWorker.cpp
  vision/ThreadedFrameSource.cpp
  vision/VideoCaptureSource.cpp
  vision/SimulatedCameraSource.cpp
)
target_include_directories(coopdyna_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopdyna_vision PUBLIC coopdyna_devices coopdyna_engine Qt6::Core
  opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d)
