sonopath_module(perception
  src/camera_intrinsics.cpp
  src/colour_mode.cpp
  src/colour_registration.cpp
  src/cylinder_crop.cpp
  src/depth_mode.cpp
  src/depth_points.cpp
  src/device_calibration.cpp
  src/head_tracker.cpp
  src/neck_cylinder.cpp
  src/mls_smoother.cpp
  src/neck_pipeline.cpp
  src/patient_selector.cpp
  src/perception_config.cpp
  src/ray_table.cpp
  src/recording_config.cpp
  src/recording_processor.cpp
  src/rigid_segment.cpp
  src/scan_frame_anchor.cpp
  src/scan_frame_estimator.cpp
  src/scan_line_fit.cpp
  src/surface_slicer.cpp
  src/trajectory_builder.cpp
)
target_include_directories(sonopath_perception SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(sonopath_perception
  PUBLIC sonopath::core Eigen3::Eigen sonopath_pcl opencv_core
  PRIVATE CGAL::CGAL)
# Boost.Graph inside CGAL trips GCC 12's -Wmaybe-uninitialized in its own templates.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/surface_slicer.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
