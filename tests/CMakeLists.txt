include(GoogleTest)
# One folder per layer; each adds its own test executables.
foreach(layer engine devices app cli widgets integration reliability)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
