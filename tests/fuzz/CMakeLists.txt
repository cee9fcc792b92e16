# libFuzzer targets (clang only): cmake -DCOOPDYNA_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ ...
# Seed corpora are in corpus/<target>/. scripts/fuzz.sh runs them.
function(coopdyna_fuzzer name source)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

coopdyna_fuzzer(fuzz_maze_parser FuzzMazeParser.cpp coopdyna_engine)
coopdyna_fuzzer(fuzz_checkpoint FuzzCheckpoint.cpp coopdyna_engine)

# Device readers: their sources are compiled into the target itself, so that libFuzzer's coverage
# instrumentation sees the parser (the coopdyna_* libraries are built without it).
set(coopdyna_devices_dir ${PROJECT_SOURCE_DIR}/devices)
function(coopdyna_device_fuzzer name source)
  coopdyna_fuzzer(${name} ${source} coopdyna_engine Qt6::Core ${ARGN})
  target_include_directories(${name} PRIVATE ${coopdyna_devices_dir})
endfunction()

coopdyna_device_fuzzer(fuzz_calibration_points FuzzCalibrationPoints.cpp)
target_sources(fuzz_calibration_points PRIVATE ${coopdyna_devices_dir}/vision/CalibrationPointsFormat.cpp)

coopdyna_device_fuzzer(fuzz_calibration_json FuzzCalibrationJson.cpp opencv_core opencv_calib3d)
target_sources(fuzz_calibration_json PRIVATE ${coopdyna_devices_dir}/vision/CalibrationFile.cpp
  ${coopdyna_devices_dir}/vision/HomographyCalibration.cpp ${coopdyna_devices_dir}/files/TextFileReader.cpp)

coopdyna_device_fuzzer(fuzz_robots_json FuzzRobotsJson.cpp)
target_sources(fuzz_robots_json PRIVATE ${coopdyna_devices_dir}/vision/RobotMarkerConfig.cpp
  ${coopdyna_devices_dir}/rig/RigConfigFile.cpp ${coopdyna_devices_dir}/simulation/DifferentialDriveRobot.cpp
  ${coopdyna_devices_dir}/files/TextFileReader.cpp)

coopdyna_device_fuzzer(fuzz_radio_decoder FuzzRadioDecoder.cpp)
target_sources(fuzz_radio_decoder PRIVATE ${coopdyna_devices_dir}/radio/RadioFrameCodec.cpp)
