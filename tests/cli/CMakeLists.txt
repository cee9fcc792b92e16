# Tests of coopdyna-cli's experiment command as a user runs it: a real process, real files.
add_executable(cli_experiment_tests ExperimentCommandTest.cpp SweepCommandTest.cpp
  ExperimentJobsTest.cpp SweepClusterTest.cpp MazeImportTest.cpp ResumeMatrixTest.cpp
  PlanningAutoCliTest.cpp CliLinkingTest.cpp WorldChangeCliTest.cpp)
target_link_libraries(cli_experiment_tests PRIVATE coopdyna_test_support Qt6::Core GTest::gtest_main)
target_compile_definitions(cli_experiment_tests PRIVATE
  COOPDYNA_CLI="$<TARGET_FILE:coopdyna-cli>"
  COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes")
add_dependencies(cli_experiment_tests coopdyna-cli)
gtest_discover_tests(cli_experiment_tests DISCOVERY_TIMEOUT 60)

# Tests of `coopdyna-cli figure` (the paper's figures and the study's charts): offscreen Qt.
if(COOPDYNA_BUILD_GUI)
  add_executable(cli_figure_tests FigureCommandTest.cpp ChangingWorldFigureTest.cpp)
  target_link_libraries(cli_figure_tests PRIVATE coopdyna_test_support coopdyna_figure_commands GTest::gtest)
  target_compile_definitions(cli_figure_tests PRIVATE
    COOPDYNA_CLI="$<TARGET_FILE:coopdyna-cli>"
    COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes")
  add_dependencies(cli_figure_tests coopdyna-cli)
  gtest_discover_tests(cli_figure_tests DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen)

  # `coopdyna-cli replay` on sessions `run --record` made (issue 30).
  add_executable(cli_replay_tests ReplayCommandTest.cpp)
  target_link_libraries(cli_replay_tests PRIVATE coopdyna_test_support Qt6::Gui GTest::gtest_main)
  target_compile_definitions(cli_replay_tests PRIVATE
    COOPDYNA_CLI="$<TARGET_FILE:coopdyna-cli>"
    COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes")
  add_dependencies(cli_replay_tests coopdyna-cli coopdyna-cli-figure)
  gtest_discover_tests(cli_replay_tests DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen)
endif()
