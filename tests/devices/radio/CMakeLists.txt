# The radio: frame codec, scheduler, simulated link, and the QSerialPort worker on a real pty pair.
add_executable(radio_tests
  RadioFrameCodecTest.cpp
  RadioPacingTest.cpp
  RadioWorkerPtyTest.cpp
  QtTestMain.cpp
)
target_link_libraries(radio_tests PRIVATE coopdyna_rig Qt6::Test GTest::gtest)
gtest_discover_tests(radio_tests DISCOVERY_TIMEOUT 60)
