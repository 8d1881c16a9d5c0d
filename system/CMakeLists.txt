# The layer that composes perception, navigation and control into one system: the typed config of every
# section, the 1 kHz cycle (ControlCycle) and the kinematic stand-in arm, the run logs and their figures.
sonopath_module(system
  src/camera_rate_perception.cpp
  src/control_cycle.cpp
  src/cycle_log.cpp
  src/data_dir.cpp
  src/frame_log.cpp
  src/frame_preparer.cpp
  src/kinematic_backend.cpp
  src/link_params.cpp
  src/log_files.cpp
  src/probe_volume.cpp
  src/run_figures.cpp
  src/sensor_faults.cpp
  src/simulation_params.cpp
  src/system_config.cpp
  src/trajectory_sink.cpp)
target_link_libraries(sonopath_system
  PUBLIC sonopath::core sonopath::perception sonopath::navigation sonopath::control nlohmann_json::nlohmann_json)
