add_library(sonopath_navigation src/weighting_factors.cpp)
add_library(sonopath::navigation ALIAS sonopath_navigation)
set_target_properties(sonopath_navigation PROPERTIES EXPORT_NAME navigation OUTPUT_NAME sonopath_navigation)
target_include_directories(sonopath_navigation PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(sonopath_navigation PUBLIC sonopath::core Eigen3::Eigen)
sonopath_warnings(sonopath_navigation)
