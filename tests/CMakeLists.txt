include(GoogleTest)
# Helpers of the tests that run the built programs as a user does (tests/support).
add_library(coopdyna_test_support INTERFACE)
target_include_directories(coopdyna_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopdyna_test_support INTERFACE Qt6::Core)
# One folder per layer; each adds its own test executables.
foreach(layer engine devices app cli widgets integration reliability firmware)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
# The run layer's no-change check (issue 26): a fixed set of experiment and sweep calls, their CSVs
# byte for byte those the code before the run layer wrote (tests/run-layer/fixtures).
add_test(NAME RunLayerFixtures
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-layer/check-fixtures.sh $<TARGET_FILE:coopdyna-cli>)
# Planners and deadlock rules are plug-ins (issue 26): outside tests and docs, each name only in
# its own files and its registration line.
add_test(NAME PluginNames COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-layer/check-plugin-names.sh)
# The window holds one RunSession and has no grid/rig branch (issue 26).
add_test(NAME WindowBackends COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-layer/check-window-backends.sh)
# No source over 600 lines without its reason at the top (issue 26).
add_test(NAME SourceSizes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-layer/check-source-sizes.sh)
