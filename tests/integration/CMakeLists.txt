# The closed loop end to end: the trial supervisor on the simulated rig, in-process and through the CLI.
add_executable(integration_tests
  SimulatedRigTrialTest.cpp
)
target_link_libraries(integration_tests PRIVATE coopdyna_rig GTest::gtest_main)
target_compile_definitions(integration_tests PRIVATE
  COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes"
  COOPDYNA_CLI="$<TARGET_FILE:coopdyna-cli>")
add_dependencies(integration_tests coopdyna-cli)
gtest_discover_tests(integration_tests DISCOVERY_TIMEOUT 60)
