# GUI tests (QtTest), run offscreen.
foreach(test MazeEditingTest ArenaPaintingTest EngineWorkerTest MazeChangeDuringRunTest GuiOptionsTest MainWindowTest LearningCurvesTest RigStationTest RigRunContinuityTest
             WorldModelViewTest TrialControlsTest LensCalibrationDialogTest
             ScreenshotTest SessionResumeTest RigSessionLifecycleTest ReplayWindowTest RunSessionTest
             RobotsTableTest ArenaFollowTest)
  add_executable(${test} ${test}.cpp)
  target_link_libraries(${test} PRIVATE coopdyna_gui coopdyna_test_support Qt6::Test)
  target_compile_definitions(${test} PRIVATE COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes")
  add_test(NAME widgets.${test} COMMAND ${test})
  set_tests_properties(widgets.${test} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 120)
endforeach()
# The screenshot test runs the real application binary.
add_dependencies(ScreenshotTest coopdyna)
target_compile_definitions(ScreenshotTest PRIVATE COOPDYNA_GUI_BINARY="$<TARGET_FILE:coopdyna>")
# The hardware path against coopdyna-robotsim (pty radio + MJPEG camera).
add_executable(HardwareStationTest HardwareStationTest.cpp)
target_link_libraries(HardwareStationTest PRIVATE coopdyna_gui coopdyna_test_support Qt6::Test)
target_compile_definitions(HardwareStationTest PRIVATE COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes"
  COOPDYNA_ROBOTSIM="$<TARGET_FILE:coopdyna-robotsim>")
add_dependencies(HardwareStationTest coopdyna-robotsim)
add_test(NAME widgets.HardwareStationTest COMMAND HardwareStationTest)
set_tests_properties(widgets.HardwareStationTest PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 120)
# Tests that measure UI latency or drive real ptys and processes run alone: on a 2-core CI machine a
# parallel test steals the cores they measure.
set_tests_properties(widgets.RigStationTest widgets.RigRunContinuityTest widgets.HardwareStationTest widgets.EngineWorkerTest
                     PROPERTIES RUN_SERIAL TRUE)
# Rig sessions killed with SIGKILL and resumed: runs the real application binary, then a window.
add_executable(RigSessionResumeTest RigSessionResumeTest.cpp)
target_link_libraries(RigSessionResumeTest PRIVATE coopdyna_gui coopdyna_test_support Qt6::Test)
target_compile_definitions(RigSessionResumeTest PRIVATE COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes"
  COOPDYNA_GUI_BINARY="$<TARGET_FILE:coopdyna>" COOPDYNA_ROBOTSIM="$<TARGET_FILE:coopdyna-robotsim>")
add_dependencies(RigSessionResumeTest coopdyna coopdyna-robotsim)
add_test(NAME widgets.RigSessionResumeTest COMMAND RigSessionResumeTest)
set_tests_properties(widgets.RigSessionResumeTest PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 240
                     RUN_SERIAL TRUE)
# The operator's walkthrough against coopdyna-robotsim (kill it mid-trial, restart it, E-STOP with a
# menu open): offscreen here; on a real X server (Xvfb, xcb) in CI's walkthrough stage, which also
# saves its screenshots (scripts/walkthrough.sh).
add_executable(OperatorWalkthroughTest OperatorWalkthroughTest.cpp)
target_link_libraries(OperatorWalkthroughTest PRIVATE coopdyna_gui coopdyna_test_support Qt6::Test)
target_compile_definitions(OperatorWalkthroughTest PRIVATE COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes"
  COOPDYNA_ROBOTSIM="$<TARGET_FILE:coopdyna-robotsim>")
add_dependencies(OperatorWalkthroughTest coopdyna-robotsim)
add_test(NAME widgets.OperatorWalkthroughTest COMMAND OperatorWalkthroughTest)
# About 100 s: after the recovery it waits for the trial to finish in robotsim's time.
set_tests_properties(widgets.OperatorWalkthroughTest PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen"
                     TIMEOUT 600 RUN_SERIAL TRUE)
# Kill -9 and resume through the one run session, for every planner and deadlock rule (issue 26):
# the real application binary on the grid (legs.csv byte for byte) and on the simulated rig.
add_executable(GuiKillResumeTest GuiKillResumeTest.cpp)
target_link_libraries(GuiKillResumeTest PRIVATE coopdyna_gui coopdyna_test_support Qt6::Test)
target_compile_definitions(GuiKillResumeTest PRIVATE COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes"
  COOPDYNA_GUI_BINARY="$<TARGET_FILE:coopdyna>")
add_dependencies(GuiKillResumeTest coopdyna)
add_test(NAME widgets.GuiKillResumeTest COMMAND GuiKillResumeTest)
set_tests_properties(widgets.GuiKillResumeTest PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 600
                     RUN_SERIAL TRUE)
# The replay window driven by mouse and keyboard (open, play, scrub, step back, a trial's mark, the
# other run), held against the recording: offscreen like the others, and on a real X server (Xvfb,
# the xcb platform) when xvfb-run is installed (scripts/setup-debian.sh installs it); CI's
# walkthrough stage runs it on Xvfb too and keeps its screenshots (scripts/walkthrough.sh).
add_executable(ReplayWalkthroughTest ReplayWalkthroughTest.cpp)
target_link_libraries(ReplayWalkthroughTest PRIVATE coopdyna_gui coopdyna_test_support Qt6::Test)
target_compile_definitions(ReplayWalkthroughTest PRIVATE COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes")
add_test(NAME widgets.ReplayWalkthroughTest COMMAND ReplayWalkthroughTest)
set_tests_properties(widgets.ReplayWalkthroughTest PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 120)
find_program(COOPDYNA_XVFB_RUN xvfb-run)
if(COOPDYNA_XVFB_RUN)
  add_test(NAME widgets.ReplayWalkthroughTestXvfb
           COMMAND ${COOPDYNA_XVFB_RUN} -a -s "-screen 0 1600x1000x24" $<TARGET_FILE:ReplayWalkthroughTest>)
  set_tests_properties(widgets.ReplayWalkthroughTestXvfb PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb" TIMEOUT 120)
endif()
