# Qt + OpenCV I/O: files, capture, tracking, radio, the simulated rig. Workers run on their own threads.
add_library(coopdyna_devices STATIC
  files/TextFileReader.cpp
  files/MazeFile.cpp
  files/JsonObjectText.cpp
  files/ExperimentCheckpointFile.cpp
  files/LegsCsv.cpp
  files/ExperimentConfigJson.cpp
  files/RunCause.cpp
  files/SessionEventLog.cpp
  files/MazeChangeEvent.cpp
  files/SessionRecorder.cpp
  files/SessionResume.cpp
  files/RecordingFile.cpp
  files/RecordingMarks.cpp
)
target_include_directories(coopdyna_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopdyna_devices PUBLIC coopdyna_engine Qt6::Core)

# The robots' radio: the frame codec and scheduler (plain C++) and the paced QSerialPort worker.
add_library(coopdyna_radio STATIC
  radio/RadioFrameCodec.cpp
  radio/RadioCommandScheduler.cpp
  radio/RadioWorker.cpp
  radio/RadioLink.cpp
  radio/PseudoTerminal.cpp
)
target_include_directories(coopdyna_radio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopdyna_radio PUBLIC coopdyna_radio_core coopdyna_engine Qt6::Core Qt6::SerialPort)

# The simulated robots and the rig: arena physics, simulated link, trial supervisor.
add_library(coopdyna_rig STATIC
  simulation/DifferentialDriveRobot.cpp
  simulation/SimulatedArena.cpp
  simulation/SimulatedRadioLink.cpp
  rig/RigTrialSupervisor.cpp
  rig/PlanningThread.cpp
  rig/RigShadowPlanner.cpp
  rig/RigHolds.cpp
  rig/SimulatedRig.cpp
  rig/RigConfigFile.cpp
  rig/LatestPoses.cpp
  rig/RigTrialRunner.cpp
  rig/PtyRobotSimulator.cpp
  rig/SimulatedRigRunner.cpp
  rig/MjpegServer.cpp
  rig/CameraPoseSource.cpp
  rig/HardwareRig.cpp
  rig/Rig.cpp
  rig/RigRecording.cpp
)
target_include_directories(coopdyna_rig PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopdyna_rig PUBLIC coopdyna_radio coopdyna_devices coopdyna_vision Qt6::Network
  opencv_core opencv_imgcodecs opencv_videoio)

# Vision: calibration (eq. 2), capture, the simulated camera and colour-marker tracking.
add_library(coopdyna_vision STATIC
  vision/HomographyCalibration.cpp
  vision/CalibrationPointsFormat.cpp
  vision/CalibrationFile.cpp
  vision/CameraIntrinsics.cpp
  vision/LensCalibration.cpp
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
  opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d opencv_aruco)
