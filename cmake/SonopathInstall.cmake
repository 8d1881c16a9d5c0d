# `cmake --install` + exported targets, so that find_package(sonopath) works for other projects.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SONOPATH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sonopath)
install(TARGETS sonopath_core sonopath_perception sonopath_navigation sonopath_control sonopath_sim sonopath_live sonopath_pcl
  EXPORT sonopathTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(module core perception navigation control sim live)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
if(SONOPATH_BUILD_APPS)
  install(TARGETS sonopath RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  if(TARGET sonopath-bench)
    install(TARGETS sonopath-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/calibration ${PROJECT_SOURCE_DIR}/data/config ${PROJECT_SOURCE_DIR}/data/robots
  DESTINATION ${CMAKE_INSTALL_DATADIR}/sonopath)
install(EXPORT sonopathTargets NAMESPACE sonopath:: DESTINATION ${SONOPATH_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/sonopathConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sonopathConfig.cmake INSTALL_DESTINATION ${SONOPATH_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sonopathConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sonopathConfig.cmake ${PROJECT_BINARY_DIR}/sonopathConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/SonopathDependencies.cmake DESTINATION ${SONOPATH_CMAKE_DIR})
