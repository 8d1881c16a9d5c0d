# Header-only so far: the controller of a later issue adds its sources here.
add_library(sonopath_control INTERFACE)
add_library(sonopath::control ALIAS sonopath_control)
set_target_properties(sonopath_control PROPERTIES EXPORT_NAME control)
target_include_directories(sonopath_control INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(sonopath_control INTERFACE sonopath::core Eigen3::Eigen)
