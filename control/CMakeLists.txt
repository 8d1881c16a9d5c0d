sonopath_module(control
  src/controller_params.cpp
  src/energy_tank.cpp
  src/passivity_monitor.cpp
  src/impedance_controller.cpp
  src/inverse_kinematics.cpp
  src/periodic_clock.cpp
  src/pseudo_inverse.cpp
  src/realtime_thread.cpp
  src/robot_config.cpp
  src/robot_description.cpp
  src/robot_model.cpp
  src/wrench_bias_observer.cpp
  src/wrench_guard.cpp)
target_link_libraries(sonopath_control PUBLIC sonopath::core Eigen3::Eigen
  PRIVATE Threads::Threads ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
target_include_directories(sonopath_control SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
