# Control laws against the differential-drive model, the simulated robots, the rig's trials.
add_executable(rig_tests
  PositionHeadingControllerTest.cpp
  SimulatedArenaTest.cpp
  RigTrialTest.cpp
  RigResumeTest.cpp
  RigConfigFileTest.cpp
  ExperimentConfigJsonTest.cpp
  SessionEventLogTest.cpp
  MazeChangeEventTest.cpp
  RigAutoPlanningTest.cpp
  RigRecordingTest.cpp
)
target_link_libraries(rig_tests PRIVATE coopdyna_rig GTest::gtest_main)
target_compile_definitions(rig_tests PRIVATE COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes")
gtest_discover_tests(rig_tests DISCOVERY_TIMEOUT 60)
