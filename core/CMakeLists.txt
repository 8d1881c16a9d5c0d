add_library(sonopath_core
  src/config_tree.cpp
)
add_library(sonopath::core ALIAS sonopath_core)
set_target_properties(sonopath_core PROPERTIES EXPORT_NAME core OUTPUT_NAME sonopath_core)
target_include_directories(sonopath_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(sonopath_core PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
sonopath_warnings(sonopath_core)
