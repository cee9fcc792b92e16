# Unit tests of the learning core (no Qt).
add_executable(engine_tests
  GridTypesTest.cpp
  MazeFormatTest.cpp
  MovingAiMapTest.cpp
  BoltzmannTest.cpp
  DynaAgentTest.cpp
  SymmetricTransformTest.cpp
  GridExecutorTest.cpp
  TrapTest.cpp
  MazeGeneratorTest.cpp
  PlannerTest.cpp
  PaperRulesTest.cpp
  CheckpointTest.cpp
  PlanUntilTest.cpp
  WorldChangeTest.cpp
)
target_link_libraries(engine_tests PRIVATE coopdyna_engine GTest::gtest_main)
target_compile_definitions(engine_tests PRIVATE COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes")
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)

# The team: cooperation over the lossy channel and the deadlock rules (issue 3).
add_executable(team_tests
  TeamChannelTest.cpp
  CooperationOrientationTest.cpp
  CooperationSpeedupTest.cpp
  DeadlockResolverTest.cpp
  ConfigurationSearchTest.cpp
)
target_link_libraries(team_tests PRIVATE coopdyna_engine GTest::gtest_main)
target_compile_definitions(team_tests PRIVATE COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes")
gtest_discover_tests(team_tests DISCOVERY_TIMEOUT 60)

# The recording and the replay (engine/replay, issue 30).
add_executable(replay_tests ReplayTest.cpp)
target_link_libraries(replay_tests PRIVATE coopdyna_engine GTest::gtest_main)
target_compile_definitions(replay_tests PRIVATE COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes")
gtest_discover_tests(replay_tests DISCOVERY_TIMEOUT 60)
