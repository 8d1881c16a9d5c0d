# `cmake --install` + exported targets, so that find_package(sonopath) works for other projects.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SONOPATH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/sonopath)
# One export set per component (sonopathConfig.cmake finds each one's dependencies only when it is asked for);
# PCL's wrapper target goes with perception.
set(SONOPATH_COMPONENTS core perception perception_io navigation control system live dds sim experiment)
foreach(module IN LISTS SONOPATH_COMPONENTS)
  set(targets sonopath_${module})
  if(module STREQUAL "perception")
    list(APPEND targets sonopath_pcl)
  elseif(module STREQUAL "dds")
    list(APPEND targets sonopath_dds_messages)
    install(FILES ${SONOPATH_DDS_MESSAGE_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sonopath/dds/msg)
  endif()
  install(TARGETS ${targets}
    EXPORT sonopath-${module}-targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT sonopath-${module}-targets NAMESPACE sonopath:: DESTINATION ${SONOPATH_CMAKE_DIR})
endforeach()
if(SONOPATH_BUILD_APPS)
  install(TARGETS sonopath RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  if(TARGET sonopath-bench)
    install(TARGETS sonopath-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/calibration ${PROJECT_SOURCE_DIR}/data/config ${PROJECT_SOURCE_DIR}/data/robots
  DESTINATION ${CMAKE_INSTALL_DATADIR}/sonopath)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/sonopathConfig.cmake.in
  ${PROJECT_BINARY_DIR}/sonopathConfig.cmake INSTALL_DESTINATION ${SONOPATH_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sonopathConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sonopathConfig.cmake ${PROJECT_BINARY_DIR}/sonopathConfigVersion.cmake
  DESTINATION ${SONOPATH_CMAKE_DIR})
