# Default mazes, presets, icons and the desktop entry.
install(DIRECTORY mazes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/coopdyna/mazes FILES_MATCHING PATTERN "*.maze")
