add_subdirectory(radio)
add_subdirectory(rig)
