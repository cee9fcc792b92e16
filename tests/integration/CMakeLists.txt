# The closed loop end to end: the trial supervisor on the simulated rig, in-process and through the CLI,
# and the simulated robots as a separate process behind a pty.
add_executable(integration_tests
  SimulatedRigTrialTest.cpp
  RobotSimProcessTest.cpp
  PtyRigTrialTest.cpp
  MjpegServerTest.cpp
  HardwareRigTest.cpp
  ${PROJECT_SOURCE_DIR}/tests/devices/radio/QtTestMain.cpp
)
target_link_libraries(integration_tests PRIVATE coopdyna_rig coopdyna_test_support Qt6::Test GTest::gtest)
target_compile_definitions(integration_tests PRIVATE
  COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes"
  COOPDYNA_CLI="$<TARGET_FILE:coopdyna-cli>"
  COOPDYNA_ROBOTSIM="$<TARGET_FILE:coopdyna-robotsim>")
add_dependencies(integration_tests coopdyna-cli coopdyna-robotsim)
gtest_discover_tests(integration_tests DISCOVERY_TIMEOUT 60)
