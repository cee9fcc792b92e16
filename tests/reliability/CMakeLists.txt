# Fault integration tests (issue 7): the rig's link, tracking and E-STOP against real ptys, and
# regressions for what the fuzz targets found.
add_executable(reliability_tests
  RigFaultTest.cpp
  FuzzRegressionTest.cpp
  ExperimentCrashTest.cpp
  SecurityTest.cpp
  InputLimitsTest.cpp
  ${PROJECT_SOURCE_DIR}/tests/devices/radio/QtTestMain.cpp
)
target_link_libraries(reliability_tests PRIVATE coopdyna_rig coopdyna_test_support Qt6::Test GTest::gtest)
target_compile_definitions(reliability_tests PRIVATE
  COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes"
  COOPDYNA_CLI="$<TARGET_FILE:coopdyna-cli>")
add_dependencies(reliability_tests coopdyna-cli)
gtest_discover_tests(reliability_tests DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE)
