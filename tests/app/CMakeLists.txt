# The cooperative experiment as a user runs it: the built coopdyna-cli in a real process, real files.
add_executable(team_cli_tests CooperativeRunCliTest.cpp)
target_link_libraries(team_cli_tests PRIVATE coopdyna_test_support Qt6::Core GTest::gtest_main)
target_compile_definitions(team_cli_tests PRIVATE
  COOPDYNA_CLI="$<TARGET_FILE:coopdyna-cli>"
  COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes")
add_dependencies(team_cli_tests coopdyna-cli)
gtest_discover_tests(team_cli_tests DISCOVERY_TIMEOUT 60)
