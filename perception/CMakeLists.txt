add_library(sonopath_perception
  src/body_tracking_json.cpp
  src/camera_intrinsics.cpp
  src/cylinder_crop.cpp
  src/depth_mode.cpp
  src/device_calibration.cpp
  src/directory_recording.cpp
  src/joint_filter.cpp
  src/mls_smoother.cpp
  src/neck_pipeline.cpp
  src/patient_selector.cpp
  src/perception_config.cpp
  src/ray_table.cpp
  src/recording_config.cpp
  src/scan_frame_estimator.cpp
  src/surface_slicer.cpp
  src/trajectory_builder.cpp
  src/trajectory_json.cpp
)
add_library(sonopath::perception ALIAS sonopath_perception)
set_target_properties(sonopath_perception PROPERTIES EXPORT_NAME perception OUTPUT_NAME sonopath_perception)
target_include_directories(sonopath_perception PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_include_directories(sonopath_perception SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(sonopath_perception
  PUBLIC sonopath::core Eigen3::Eigen sonopath_pcl opencv_core
  PRIVATE opencv_imgcodecs nlohmann_json::nlohmann_json CGAL::CGAL)
sonopath_warnings(sonopath_perception)
# Boost.Graph inside CGAL trips GCC 12's -Wmaybe-uninitialized in its own templates.
set_source_files_properties(src/surface_slicer.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
