# Qt + OpenCV I/O: files, capture, tracking, radio, the simulated rig. Workers run on their own threads.
add_library(coopdyna_devices STATIC
  files/TextFileReader.cpp
  files/MazeFile.cpp
)
target_include_directories(coopdyna_devices PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopdyna_devices PUBLIC coopdyna_engine Qt6::Core)
