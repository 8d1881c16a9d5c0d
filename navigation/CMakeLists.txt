sonopath_module(navigation
  src/navigation_params.cpp
  src/navigator.cpp
  src/offset_blend.cpp
  src/path_spline.cpp
  src/scan_frame_track.cpp
  src/trajectory_update.cpp)
target_link_libraries(sonopath_navigation PUBLIC sonopath::core Eigen3::Eigen)
