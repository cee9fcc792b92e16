# The learning core: plain C++20 and Eigen, no Qt and no I/O.
add_library(coopdyna_engine STATIC
  grid/GridTypes.cpp
  grid/Maze.cpp
  grid/MazeChange.cpp
  grid/MazeFormat.cpp
  grid/MazeGenerator.cpp
  grid/MovingAiMap.cpp
  learning/WorldModel.cpp
  learning/SymmetricTransform.cpp
  learning/DynaAgent.cpp
  learning/StaleCells.cpp
  plugins/PluginParameter.cpp
  plugins/StateText.cpp
  planners/Planner.cpp
  planners/PlannerRegistry.cpp
  planners/DynaPiPlanner.cpp
  planners/DynaQPlanner.cpp
  planners/DynaQPlusPlanner.cpp
  planners/PrioritizedPlanner.cpp
  team/TeamChannel.cpp
  team/DeadlockResolver.cpp
  team/YieldDeadlockRule.cpp
  team/RandomDeadlockRule.cpp
  team/PriorityInheritance.cpp
  team/DeadlockRuleRegistry.cpp
  team/ConfigurationSearch.cpp
  team/JointPathSearch.cpp
  experiment/ExperimentConfig.cpp
  experiment/GridExecutor.cpp
  experiment/TrialStatistics.cpp
  experiment/Checkpoint.cpp
  replay/DecisionLog.cpp
  replay/TeamReplay.cpp
  replay/RunRecording.cpp
  replay/RunReplay.cpp
  control/PositionHeadingController.cpp
)
target_include_directories(coopdyna_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopdyna_engine PUBLIC Eigen3::Eigen)
set_target_properties(coopdyna_engine PROPERTIES AUTOMOC OFF)
