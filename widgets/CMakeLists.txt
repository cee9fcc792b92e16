# Qt Widgets views over the run layer's snapshots (app/run/TeamSnapshot.h): arena, maze editing, world models, controls, charts, table.
# They read immutable snapshots and never block on the engine.
add_library(coopdyna_widgets STATIC
  ReplaySnapshot.cpp
  ReplayTimeline.cpp
  RobotColours.cpp
  GroundToDevice.cpp
  ArenaPainter.cpp
  ArenaView.cpp
  ArenaViewNavigation.cpp
  MazeDocument.cpp
  MazeEditCommand.cpp
  WorldModelView.cpp
  WorldModelsPanel.cpp
  TrialControlsPanel.cpp
  LearningCurvesView.cpp
  RobotsTableModel.cpp
  RobotsTableView.cpp
  NoticeBanner.cpp
  NoticeKey.cpp
  CalibrationSession.cpp
  LensCalibrationDialog.cpp
)
target_include_directories(coopdyna_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopdyna_widgets PUBLIC coopdyna_run_model coopdyna_engine coopdyna_devices Qt6::Widgets Qt6::Charts)
target_link_libraries(coopdyna_widgets PUBLIC coopdyna_vision)
