# Default mazes, presets, icons and the desktop entry.
install(DIRECTORY mazes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/coopdyna/mazes FILES_MATCHING PATTERN "*.maze")
if(COOPDYNA_BUILD_GUI)
  install(FILES coopdyna.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES icons/coopdyna.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
endif()
