add_library(sonopath_sim
  src/clinic_scene.cpp
  src/ground_truth.cpp
  src/scenario.cpp
  src/synthetic_recording.cpp
  src/trajectory_evaluation.cpp
  src/virtual_kinect.cpp
)
add_library(sonopath::sim ALIAS sonopath_sim)
set_target_properties(sonopath_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME sonopath_sim)
target_include_directories(sonopath_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(sonopath_sim
  PUBLIC sonopath::perception
  PRIVATE mujoco::mujoco opencv_imgcodecs nlohmann_json::nlohmann_json Threads::Threads)
sonopath_warnings(sonopath_sim)
