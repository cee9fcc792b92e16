# Executables: command lines, wiring of threads and signals, settings. No algorithms here.
# coopdyna-cli links only Qt Core, the engine and the file formats: the commands that need OpenCV,
# the radio or Qt Widgets/Charts run in programs beside it (coopdyna-cli-devices,
# coopdyna-cli-figure), which it starts in its place (cli/CliDispatch.h, docs/architecture.md).
add_library(coopdyna_cli_commands STATIC
  cli/CliSupport.cpp
  cli/LearnerOptions.cpp
  cli/RunCheckpoint.cpp
  cli/ExperimentCommand.cpp
  cli/MazeCommand.cpp
  cli/SweepPlan.cpp
  cli/WorldChangeOption.cpp
  cli/SweepCommand.cpp
  cli/SweepCluster.cpp
)
target_include_directories(coopdyna_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopdyna_cli_commands PUBLIC coopdyna_devices Qt6::Core)

# The command list, --help and the hand-over to the program that runs a command.
add_library(coopdyna_cli_dispatch STATIC cli/CliDispatch.cpp)
target_include_directories(coopdyna_cli_dispatch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopdyna_cli_dispatch PUBLIC Qt6::Core)
if(COOPDYNA_BUILD_GUI)
  target_compile_definitions(coopdyna_cli_dispatch PRIVATE COOPDYNA_WITH_FIGURES)
endif()

add_executable(coopdyna-cli cli/main.cpp)
target_compile_definitions(coopdyna-cli PRIVATE COOPDYNA_VERSION="${PROJECT_VERSION}")
target_link_libraries(coopdyna-cli PRIVATE coopdyna_cli_commands coopdyna_cli_dispatch)
install(TARGETS coopdyna-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The camera and rig commands (run, bench, calibrate, calibrate-camera, track): OpenCV, the radio.
add_library(coopdyna_cli_device_commands STATIC
  cli/RunCommand.cpp
  cli/BenchCommand.cpp
  cli/LatencyBench.cpp
  cli/CalibrateCommand.cpp
  cli/CalibrateCameraCommand.cpp
  cli/TrackCommand.cpp
)
target_link_libraries(coopdyna_cli_device_commands PUBLIC coopdyna_cli_commands coopdyna_vision
  coopdyna_rig)
add_executable(coopdyna-cli-devices cli/DevicesMain.cpp)
target_compile_definitions(coopdyna-cli-devices PRIVATE COOPDYNA_VERSION="${PROJECT_VERSION}")
target_link_libraries(coopdyna-cli-devices PRIVATE coopdyna_cli_device_commands coopdyna_cli_dispatch)
install(TARGETS coopdyna-cli-devices RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Building coopdyna-cli builds every program it hands commands to (the tests depend on it alone).
add_dependencies(coopdyna-cli coopdyna-cli-devices)

# coopdyna-robotsim: the simulated rig behind a pty (and, with the vision code, an MJPEG camera).
# The paper's arena is built in (resources/coopdyna.qrc): without --maze it opens that.
set_source_files_properties(${PROJECT_SOURCE_DIR}/resources/coopdyna.qrc PROPERTIES SKIP_AUTORCC OFF)
add_executable(coopdyna-robotsim robotsim/main.cpp ${PROJECT_SOURCE_DIR}/resources/coopdyna.qrc)
set_target_properties(coopdyna-robotsim PROPERTIES AUTORCC ON)
target_include_directories(coopdyna-robotsim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopdyna-robotsim PRIVATE coopdyna_rig coopdyna_vision Qt6::Core)
if(COOPDYNA_ROBOT_EMULATOR) # --firmware: the robots run the firmware ELF on simavr (firmware/)
  target_sources(coopdyna-robotsim PRIVATE robotsim/FirmwareRobotController.cpp)
  target_link_libraries(coopdyna-robotsim PRIVATE coopdyna_robot_emulator)
  target_compile_definitions(coopdyna-robotsim PRIVATE COOPDYNA_ROBOT_EMULATOR=1
    COOPDYNA_FIRMWARE_ELF="${COOPDYNA_FIRMWARE_ELF}")
endif()
install(TARGETS coopdyna-robotsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# `coopdyna-cli figure`: the paper's figures and the study's charts, painted offscreen with the
# widgets and Qt Charts, by coopdyna-cli-figure (a QApplication).
if(COOPDYNA_BUILD_GUI)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/resources/coopdyna.qrc PROPERTIES SKIP_AUTORCC OFF)
  add_library(coopdyna_figure_commands STATIC
    cli/FigureCommand.cpp
    cli/AblationFigure.cpp
    cli/CurvesFigure.cpp
    cli/ChangingWorldFigure.cpp
    cli/PlotCharts.cpp
    cli/StudyFigures.cpp
    cli/ReplayCommand.cpp
    ${PROJECT_SOURCE_DIR}/resources/coopdyna.qrc
  )
  set_target_properties(coopdyna_figure_commands PROPERTIES AUTORCC ON)
  target_link_libraries(coopdyna_figure_commands PUBLIC coopdyna_cli_commands coopdyna_widgets Qt6::Widgets Qt6::Charts
    opencv_core opencv_imgproc opencv_videoio) # replay --video: cv::VideoWriter
  add_executable(coopdyna-cli-figure cli/FigureMain.cpp)
  target_compile_definitions(coopdyna-cli-figure PRIVATE COOPDYNA_VERSION="${PROJECT_VERSION}")
  target_link_libraries(coopdyna-cli-figure PRIVATE coopdyna_figure_commands coopdyna_cli_dispatch)
  install(TARGETS coopdyna-cli-figure RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  add_dependencies(coopdyna-cli coopdyna-cli-figure)
endif()

# The run layer (docs/architecture.md): one RunSession over pluggable backends (the grid executor,
# the rig: simulated or hardware), the session's bookkeeping and recording thread, the snapshots
# the views read. Qt Core and Gui (images), the engine, the devices; no widgets.
if(COOPDYNA_BUILD_GUI)
  # What the views read (the snapshots, the states, the causes' words): its own library, so that a
  # program that paints (coopdyna-cli-figure) links no backend, radio or camera.
  add_library(coopdyna_run_model STATIC
    run/RunState.cpp
    run/RunCauseText.cpp
    run/TeamSnapshot.cpp
  )
  target_include_directories(coopdyna_run_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/run)
  target_link_libraries(coopdyna_run_model PUBLIC coopdyna_engine coopdyna_devices Qt6::Core)
  add_library(coopdyna_run STATIC
    run/RunBackend.cpp
    run/RecorderThread.cpp
    run/RunLedger.cpp
    run/MazeChangeSchedule.cpp
    run/EngineWorker.cpp
    run/GridBackend.cpp
    run/StationCameraPoseSource.cpp
    run/SimulatedStationRig.cpp
    run/RigSnapshot.cpp
    run/RigCycleObserver.cpp
    run/RigBackend.cpp
    run/RunSession.cpp
  )
  target_include_directories(coopdyna_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/run)
  target_link_libraries(coopdyna_run PUBLIC coopdyna_run_model coopdyna_engine coopdyna_devices
    coopdyna_rig coopdyna_vision Qt6::Core Qt6::Gui)

# The operator GUI: the main window and its parts over one RunSession.
  add_library(coopdyna_gui STATIC
    gui/ReplayWindow.cpp
    gui/StatusRateText.cpp
    gui/StatusFields.cpp
    gui/EmergencyStopKey.cpp
    gui/GuiOptions.cpp
    gui/MainWindow.cpp
    gui/MainWindowBuild.cpp
    gui/MainWindowCalibration.cpp
    gui/MainWindowSettings.cpp
    gui/MainWindowHelp.cpp
    gui/MainWindowRunControls.cpp
    gui/MainWindowMaze.cpp
  )
  target_include_directories(coopdyna_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/gui)
  target_link_libraries(coopdyna_gui PUBLIC coopdyna_run coopdyna_widgets coopdyna_devices Qt6::Widgets)
  target_link_libraries(coopdyna_gui PUBLIC coopdyna_rig coopdyna_vision)

  set_source_files_properties(${PROJECT_SOURCE_DIR}/resources/coopdyna.qrc PROPERTIES SKIP_AUTORCC OFF)
  add_executable(coopdyna gui/main.cpp ${PROJECT_SOURCE_DIR}/resources/coopdyna.qrc)
  set_target_properties(coopdyna PROPERTIES AUTORCC ON)
  target_compile_definitions(coopdyna PRIVATE COOPDYNA_VERSION="${PROJECT_VERSION}")
  target_link_libraries(coopdyna PRIVATE coopdyna_gui)
  install(TARGETS coopdyna RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
