# Speed targets live here, never in unit tests (docs/performance.md).
add_executable(engine_benchmarks EngineBenchmarks.cpp)
target_link_libraries(engine_benchmarks PRIVATE coopdyna_engine benchmark::benchmark)
target_compile_definitions(engine_benchmarks PRIVATE COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes")
add_executable(scale_benchmarks ScaleBenchmarks.cpp)
target_link_libraries(scale_benchmarks PRIVATE coopdyna_engine benchmark::benchmark)

add_executable(vision_benchmarks VisionBenchmarks.cpp)
target_link_libraries(vision_benchmarks PRIVATE coopdyna_vision benchmark::benchmark)
if(COOPDYNA_BUILD_GUI)
  add_executable(widgets_benchmarks WidgetsBenchmarks.cpp)
  target_link_libraries(widgets_benchmarks PRIVATE coopdyna_widgets benchmark::benchmark)
endif()

if(COOPDYNA_ROBOT_EMULATOR) # the robot firmware on simavr (firmware/, docs/robot.md)
  add_executable(firmware_benchmarks FirmwareBenchmarks.cpp)
  target_link_libraries(firmware_benchmarks PRIVATE coopdyna_robot_emulator coopdyna_radio benchmark::benchmark)
  target_compile_definitions(firmware_benchmarks PRIVATE COOPDYNA_FIRMWARE_ELF="${COOPDYNA_FIRMWARE_ELF}")
endif()

# Replay (issue 30): scrubbing a one-hour, 16-robot simulated-rig session; the recording's cost.
add_executable(replay_benchmarks ReplayBenchmarks.cpp)
target_link_libraries(replay_benchmarks PRIVATE coopdyna_rig benchmark::benchmark)
target_compile_definitions(replay_benchmarks PRIVATE COOPDYNA_MAZE_DIR="${PROJECT_SOURCE_DIR}/resources/mazes")
