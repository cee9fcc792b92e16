include(GoogleTest)
add_subdirectory(engine)
