sonopath_module(sim
  src/arm_mjcf.cpp
  src/camera_placement.cpp
  src/clinic_camera.cpp
  src/clinic_scene.cpp
  src/closed_loop_scenario.cpp
  src/ground_truth.cpp
  src/recording_scenario.cpp
  src/scan_world.cpp
  src/scene_snapshot.cpp
  src/sim_robot_backend.cpp
  src/live_world.cpp
  src/synthetic_recording.cpp
  src/tissue_model.cpp
  src/virtual_kinect.cpp
  src/world_truth.cpp
)
target_link_libraries(sonopath_sim
  PUBLIC sonopath::system sonopath::perception_io sonopath::control nlohmann_json::nlohmann_json
  PRIVATE mujoco::mujoco opencv_imgproc opencv_imgcodecs Threads::Threads
    ${SONOPATH_OSMESA_LIBRARY})
target_include_directories(sonopath_sim SYSTEM PRIVATE ${SONOPATH_OSMESA_INCLUDE})
