# Executables: command lines, wiring of threads and signals, settings. No algorithms here.
add_library(coopdyna_cli_commands STATIC
  cli/CliSupport.cpp
  cli/ExperimentCommand.cpp
  cli/RunCommand.cpp
  cli/BenchCommand.cpp
  cli/MazeCommand.cpp
  cli/SweepPlan.cpp
  cli/SweepCommand.cpp
  cli/CalibrateCommand.cpp
  cli/TrackCommand.cpp
)
target_include_directories(coopdyna_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopdyna_cli_commands PUBLIC coopdyna_devices Qt6::Core)
target_link_libraries(coopdyna_cli_commands PUBLIC coopdyna_vision)
target_link_libraries(coopdyna_cli_commands PUBLIC coopdyna_rig)

add_executable(coopdyna-cli cli/main.cpp)
target_compile_definitions(coopdyna-cli PRIVATE COOPDYNA_VERSION="${PROJECT_VERSION}")
target_link_libraries(coopdyna-cli PRIVATE coopdyna_cli_commands)
install(TARGETS coopdyna-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# coopdyna-robotsim: the simulated rig behind a pty (and, with the vision code, an MJPEG camera).
add_executable(coopdyna-robotsim robotsim/main.cpp)
target_include_directories(coopdyna-robotsim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopdyna-robotsim PRIVATE coopdyna_rig coopdyna_vision Qt6::Core)
install(TARGETS coopdyna-robotsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
